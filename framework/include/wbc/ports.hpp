#pragma once
// Input and output ports, members of a component. An output owns its value; an input points at
// the value of the output it is connected to (zero-copy), or at a one-tick delay buffer.

namespace wbc {

class Interface;

template <class T>
class Output {
 public:
  T& operator*() { return value_; }
  T* operator->() { return &value_; }
  const T& operator*() const { return value_; }
  const T* operator->() const { return &value_; }

 private:
  friend class Interface;
  T value_{};
};

template <class T>
class Input {
 public:
  const T& operator*() const { return *static_cast<const T*>(value_); }
  const T* operator->() const { return static_cast<const T*>(value_); }
  // False for an optional input left unconnected; it then reads a default-constructed value.
  bool connected() const { return connected_; }

 private:
  friend class Interface;
  const void* value_ = nullptr;
  bool connected_ = false;
};

}  // namespace wbc
