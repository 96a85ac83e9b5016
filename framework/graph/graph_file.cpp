// Graph XML reader. Schema (every element and attribute is checked; anything else is an error):
//
//   <graph rate="1000" duration="5">           rate in Hz, duration in s (both optional)
//     <plugin path="dir-or-file.so"/>          relative to this file
//     <include file="other.xml">               the other graph's components and connections
//       <set name="inst.param" value="v"/>     override a parameter of the included graph
//     </include>
//     <component name="n" type="T" rate="500"> rate must divide the graph rate
//       <param name="p" value="v"/>
//     </component>
//     <connect from="a.out" to="b.in" delay="1"/>   delay="1": b reads a's previous tick
//     <disconnect to="b.in"/>                  remove an included connection
//     <set name="inst.param" value="v"/>       override any parameter, included ones too
//     <log port="a.out"/>                      what --log records (default: every output)
//   </graph>

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <set>

#include "graph/graph_spec.hpp"
#include "wbc/xml_error.hpp"

namespace fs = std::filesystem;

namespace wbc {

ComponentSpec* GraphSpec::find(const std::string& instance) {
  for (auto& c : components)
    if (c.name == instance) return &c;
  return nullptr;
}

namespace {

using tinyxml2::XMLElement;

bool valid_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

class Reader {
 public:
  explicit Reader(GraphSpec& out) : out_(out) {}

  void read_text(const std::string& text, const std::string& name, const std::string& base_dir) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      throw ConfigError({name, std::max(1, doc.ErrorLineNum()), ""}, describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
    }
    const XMLElement* root = doc.RootElement();
    if (!root) throw ConfigError({name, 1, ""}, "malformed XML: no root element");
    if (const XMLElement* second = root->NextSiblingElement())
      throw ConfigError({name, second->GetLineNum(), ""},
                        "a second root element <" + std::string(second->Name()) + "> (a graph file holds one <graph>)");
    read_graph(*root, name, base_dir);
  }

  void read_file(const std::string& path, const SourceLoc* from) {
    std::error_code ec;
    fs::path p = fs::absolute(path, ec).lexically_normal();
    const fs::file_status st = fs::status(p, ec);
    if (!fs::is_regular_file(st)) {
      // The real cause: missing, a directory, a FIFO or device, a loop of symbolic links.
      const std::string why = ec == std::errc::too_many_symbolic_link_levels ? "is a loop of symbolic links"
                              : fs::is_directory(st)                        ? "is a directory"
                              : fs::exists(st)                              ? "is not a regular file"
                              : fs::is_symlink(fs::symlink_status(p, ec))   ? "is a dangling symbolic link"
                                                                            : "not found";
      if (from) throw ConfigError(*from, "included graph '" + path + "' " + why);
      throw ConfigError("graph file '" + path + "' " + why);
    }
    if (auto it = std::find(stack_.begin(), stack_.end(), p.string()); it != stack_.end()) {
      std::string chain;
      for (; it != stack_.end(); ++it) chain += fs::path(*it).filename().string() + " -> ";
      throw ConfigError(*from, "include cycle: " + chain + p.filename().string() +
                                   (stack_.back() == p.string() ? " (includes itself)" : ""));
    }
    FILE* f = std::fopen(p.c_str(), "rb");
    if (!f) throw ConfigError("cannot read graph file '" + path + "'");
    std::string text;
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
    stack_.push_back(p.string());
    read_text(text, from ? display_name(p) : path, p.parent_path().string());
    stack_.pop_back();
  }

 private:
  // Included files are named relative to the working directory when below it, else absolute.
  static std::string display_name(const fs::path& p) {
    std::error_code ec;
    fs::path rel = fs::relative(p, fs::current_path(ec), ec);
    if (!ec && !rel.empty() && rel.native().rfind("..", 0) != 0) return rel.string();
    return p.string();
  }

  SourceLoc loc(const std::string& file, const XMLElement& e) { return {file, e.GetLineNum(), ""}; }

  void check_attributes(const XMLElement& e, const std::string& file,
                        std::initializer_list<const char*> allowed) {
    for (auto* a = e.FirstAttribute(); a; a = a->Next()) {
      bool ok = false;
      for (const char* n : allowed) ok = ok || std::string(n) == a->Name();
      if (!ok) {
        std::string list;
        for (const char* n : allowed) list += (list.empty() ? "" : ", ") + std::string(n);
        throw ConfigError(loc(file, e), "unknown attribute '" + std::string(a->Name()) + "' on <" +
                                            e.Name() + "> (allowed: " + list + ")");
      }
    }
  }

  std::string required(const XMLElement& e, const std::string& file, const char* attr) {
    const char* v = e.Attribute(attr);
    if (!v || !*v)
      throw ConfigError(loc(file, e),
                        "<" + std::string(e.Name()) + "> needs attribute '" + attr + "'");
    return v;
  }

  double positive_number(const XMLElement& e, const std::string& file, const char* attr) {
    std::string v = e.Attribute(attr);
    double x = 0;
    auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(x) || x <= 0)
      throw ConfigError(loc(file, e), std::string("attribute '") + attr +
                                          "' expects a positive number, got '" + v + "'");
    return x;
  }

  PortRef port_ref(const XMLElement& e, const std::string& file, const char* attr) {
    std::string v = required(e, file, attr);
    size_t dot = v.find('.');
    PortRef r;
    if (dot != std::string::npos) r = {v.substr(0, dot), v.substr(dot + 1)};
    if (dot == std::string::npos || !valid_identifier(r.instance) || !valid_identifier(r.port))
      throw ConfigError(loc(file, e), std::string("attribute '") + attr +
                                          "' expects 'instance.port', got '" + v + "'");
    return r;
  }

  struct Override {
    std::string target;
    std::string value;
    SourceLoc loc;
  };

  Override read_set(const XMLElement& e, const std::string& file) {
    check_attributes(e, file, {"name", "value"});
    Override o{required(e, file, "name"), e.Attribute("value") ? e.Attribute("value") : "",
               loc(file, e)};
    if (!e.Attribute("value"))
      throw ConfigError(o.loc, "<set> needs attribute 'value'");
    return o;
  }

  void apply(const Override& o) {
    size_t dot = o.target.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == o.target.size())
      throw ConfigError(o.loc, "<set name> expects 'instance.param', got '" + o.target + "'");
    std::string inst = o.target.substr(0, dot);
    ComponentSpec* c = out_.find(inst);
    if (!c) throw ConfigError(o.loc, "<set> names unknown component '" + inst + "'");
    c->params[o.target.substr(dot + 1)] = {o.value, o.loc};
  }

  void read_graph(const XMLElement& root, const std::string& file, const std::string& base_dir) {
    if (std::string(root.Name()) != "graph")
      throw ConfigError(loc(file, root),
                        "root element must be <graph>, got <" + std::string(root.Name()) + ">");
    check_attributes(root, file, {"rate", "duration"});
    // Outer attributes win over included ones: an include is read before the outer values are set.
    std::optional<double> rate, duration;
    if (root.Attribute("rate")) rate = positive_number(root, file, "rate");
    if (root.Attribute("duration")) duration = positive_number(root, file, "duration");

    std::vector<Override> sets;
    for (const XMLElement* e = root.FirstChildElement(); e; e = e->NextSiblingElement()) {
      std::string tag = e->Name();
      if (tag == "plugin") {
        check_attributes(*e, file, {"path"});
        fs::path p = required(*e, file, "path");
        if (p.is_relative()) p = fs::path(base_dir) / p;
        out_.plugins.push_back({p.lexically_normal().string(), loc(file, *e)});
      } else if (tag == "include") {
        check_attributes(*e, file, {"file"});
        fs::path p = required(*e, file, "file");
        if (p.is_relative()) p = fs::path(base_dir) / p;
        SourceLoc at = loc(file, *e);
        read_file(p.string(), &at);
        for (const XMLElement* s = e->FirstChildElement(); s; s = s->NextSiblingElement()) {
          if (std::string(s->Name()) != "set")
            throw ConfigError(loc(file, *s), "unknown element <" + std::string(s->Name()) +
                                                 "> inside <include> (allowed: set)");
          apply(read_set(*s, file));
        }
      } else if (tag == "component") {
        read_component(*e, file);
      } else if (tag == "connect") {
        check_attributes(*e, file, {"from", "to", "delay"});
        ConnectionSpec c{port_ref(*e, file, "from"), port_ref(*e, file, "to"), false,
                         loc(file, *e)};
        if (const char* d = e->Attribute("delay")) {
          std::string ds = d;
          if (ds == "1") c.delay = true;
          else if (ds != "0")
            throw ConfigError(c.loc, "attribute 'delay' expects 0 or 1 (ticks), got '" + ds + "'");
        }
        for (const auto& other : out_.connections)
          if (other.to.str() == c.to.str())
            throw ConfigError(c.loc, "input '" + c.to.str() + "' is already connected at " +
                                         other.loc.str() + " (use <disconnect> first)");
        out_.connections.push_back(c);
      } else if (tag == "disconnect") {
        check_attributes(*e, file, {"to"});
        PortRef to = port_ref(*e, file, "to");
        auto it = std::find_if(out_.connections.begin(), out_.connections.end(),
                               [&](const ConnectionSpec& c) { return c.to.str() == to.str(); });
        if (it == out_.connections.end())
          throw ConfigError(loc(file, *e), "<disconnect>: input '" + to.str() +
                                               "' is not connected");
        out_.connections.erase(it);
      } else if (tag == "set") {
        sets.push_back(read_set(*e, file));
      } else if (tag == "log") {
        check_attributes(*e, file, {"port"});
        out_.logs.push_back({port_ref(*e, file, "port"), loc(file, *e)});
      } else {
        throw ConfigError(loc(file, *e),
                          "unknown element <" + tag +
                              "> (allowed: plugin, include, component, connect, disconnect, set, "
                              "log)");
      }
    }
    for (const auto& s : sets) apply(s);
    if (rate) {
      out_.rate_hz = *rate;
      out_.rate_loc = loc(file, root);
    }
    if (duration) {
      out_.duration_s = duration;
      out_.duration_loc = loc(file, root);
    }
  }

  void read_component(const XMLElement& e, const std::string& file) {
    check_attributes(e, file, {"name", "type", "rate"});
    ComponentSpec c;
    c.loc = loc(file, e);
    c.name = required(e, file, "name");
    c.type = required(e, file, "type");
    if (!valid_identifier(c.name))
      throw ConfigError(c.loc, "component name '" + c.name +
                                   "' must be an identifier (letters, digits, _)");
    if (const ComponentSpec* other = out_.find(c.name))
      throw ConfigError(c.loc, "duplicate component name '" + c.name + "' (first defined at " +
                                   other->loc.str() + ")");
    if (e.Attribute("rate")) {
      c.rate_hz = positive_number(e, file, "rate");
      c.rate_loc = c.loc;
    }
    for (const XMLElement* p = e.FirstChildElement(); p; p = p->NextSiblingElement()) {
      if (std::string(p->Name()) != "param")
        throw ConfigError(loc(file, *p), "unknown element <" + std::string(p->Name()) +
                                             "> inside <component> (allowed: param)");
      check_attributes(*p, file, {"name", "value"});
      std::string name = required(*p, file, "name");
      if (!p->Attribute("value")) throw ConfigError(loc(file, *p), "<param> needs attribute 'value'");
      if (auto it = c.params.find(name); it != c.params.end())
        throw ConfigError(loc(file, *p), "parameter '" + name + "' set twice (first at " +
                                             it->second.loc.str() + ")");
      c.params[name] = {p->Attribute("value"), loc(file, *p)};
    }
    out_.components.push_back(std::move(c));
  }

  GraphSpec& out_;
  std::vector<std::string> stack_;
};

}  // namespace

namespace {

// A duration of no whole tick would mean "no duration" (run until a stop) downstream.
void check_duration(const GraphSpec& spec) {
  if (spec.duration_s && ticks_of(*spec.duration_s, spec.rate_hz) == 0) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "duration %g s is shorter than one tick at %g Hz (%g s)", *spec.duration_s,
                  spec.rate_hz, 1.0 / spec.rate_hz);
    throw ConfigError(spec.duration_loc, msg);
  }
}

}  // namespace

std::uint64_t ticks_of(double duration_s, double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(duration_s * rate_hz));
}

GraphSpec load_graph_file(const std::string& path) {
  GraphSpec spec;
  spec.file = path;
  Reader(spec).read_file(path, nullptr);
  check_duration(spec);
  return spec;
}

GraphSpec load_graph_text(const std::string& text, const std::string& name,
                          const std::string& base_dir) {
  GraphSpec spec;
  spec.file = name;
  Reader(spec).read_text(text, name, base_dir);
  check_duration(spec);
  return spec;
}

void apply_override(GraphSpec& spec, const std::string& assignment) {
  SourceLoc at{"", 0, "--set " + assignment};
  size_t eq = assignment.find('=');
  std::string target = assignment.substr(0, eq);
  size_t dot = target.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == target.size())
    throw ConfigError(at, "expects NAME.PARAM=VALUE");
  std::string inst = target.substr(0, dot);
  ComponentSpec* c = spec.find(inst);
  if (!c) {
    std::string names;
    for (const auto& k : spec.components) names += (names.empty() ? "" : ", ") + k.name;
    throw ConfigError(at, "unknown component '" + inst + "' (graph has: " + names + ")");
  }
  c->params[target.substr(dot + 1)] = {assignment.substr(eq + 1), at};
}

}  // namespace wbc
