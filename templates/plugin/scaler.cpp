// A minimal component: out = gain * in, per channel. Shows ports, a parameter with unit and range,
// configure-time checks, the real-time update and a summary key.
#include "wbc/plugin.hpp"
#include "wbc/types/signal.hpp"

namespace my_plugin {

class Scaler : public wbc::Component {
 public:
  void declare(wbc::Interface& io) override {
    io.doc("Multiplies a signal by a gain");
    io.input("in", in_).doc("signal to scale");
    io.output("out", out_).doc("gain * in");
    io.param("gain", gain_, 2.0).range(-1e3, 1e3).doc("the factor");
  }
  void configure() override { out_->size = in_->size; }  // upstream is configured first
  void update(const wbc::Tick&) override {               // no allocation, no I/O here
    for (int k = 0; k < in_->size; ++k) out_->v[k] = gain_ * in_->v[k];
  }
  void summarize(wbc::Summary& s) const override {
    s.set("scaler_last_output", out_->size > 0 ? out_->v[0] : 0.0);
  }

 private:
  wbc::Input<wbc::Signal> in_;
  wbc::Output<wbc::Signal> out_;
  double gain_ = 2.0;
};

}  // namespace my_plugin

WBC_PLUGIN("my_plugin", WBC_COMPONENT("Scaler", my_plugin::Scaler, "Multiplies a signal by a gain"))
