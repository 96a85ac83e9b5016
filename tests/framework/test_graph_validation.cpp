// Every graph validation error: its message and the line it names.
#include <sys/stat.h>

#include "support/test_util.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

// Line numbers below count from the first line of each raw string.
TEST(GraphValidation, ValidGraphBuilds) {
  Graph g = build_text(R"(<graph rate="1000">
  <component name="c" type="Counter"/>
  <component name="a" type="Adder"/>
  <connect from="c.out" to="a.in"/>
</graph>)");
  ASSERT_EQ(g.instances.size(), 2u);
  EXPECT_EQ(g.instances[0]->name, "c");
}

TEST(GraphValidation, MalformedXml) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\">\n</graph>"),
            "g.xml:2: malformed XML: mismatched element (XMLElement name=component)");
  EXPECT_EQ(config_error("<graph>\n\n  <component name=\"c\" type=\"Counter\"/>\n"),
            "g.xml:1: malformed XML: unclosed element or unexpected end of file");
  EXPECT_EQ(config_error("<graph>\n  <component name=c/>\n</graph>"),
            "g.xml:2: malformed XML: parsing attribute (XMLElement name=component)");
  EXPECT_EQ(config_error(""), "g.xml:1: malformed XML: empty document");
}

TEST(GraphValidation, RootMustBeGraph) {
  EXPECT_EQ(config_error("\n<graf/>"), "g.xml:2: root element must be <graph>, got <graf>");
}

TEST(GraphValidation, UnknownElementAndAttribute) {
  EXPECT_THAT(config_error("<graph>\n\n  <compnent name=\"c\"/>\n</graph>"),
              HasSubstr("g.xml:3: unknown element <compnent>"));
  EXPECT_THAT(config_error("<graph>\n  <component name=\"c\" typ=\"Counter\"/>\n</graph>"),
              HasSubstr("g.xml:2: unknown attribute 'typ' on <component>"));
  EXPECT_THAT(config_error("<graph speed=\"2\">\n</graph>"),
              HasSubstr("g.xml:1: unknown attribute 'speed' on <graph>"));
}

TEST(GraphValidation, UnknownType) {
  EXPECT_THAT(config_error("<graph>\n  <component name=\"c\" type=\"Nope\"/>\n</graph>"),
              HasSubstr("g.xml:2: unknown component type 'Nope' (known: Adder, AllParams, "));
}

TEST(GraphValidation, DuplicateInstanceName) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"c\" type=\"Counter\"/>\n</graph>"),
            "g.xml:3: duplicate component name 'c' (first defined at g.xml:2)");
}

TEST(GraphValidation, BadInstanceName) {
  EXPECT_THAT(config_error("<graph>\n  <component name=\"a.b\" type=\"Counter\"/>\n</graph>"),
              HasSubstr("g.xml:2: component name 'a.b' must be an identifier"));
}

TEST(GraphValidation, UnknownParameter) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\">\n"
                         "    <param name=\"scal\" value=\"2\"/>\n  </component>\n</graph>"),
            "g.xml:3: component 'c' (Counter) has no parameter 'scal' (parameters: scale)");
}

TEST(GraphValidation, WrongValueType) {
  const char* g = "<graph>\n  <component name=\"p\" type=\"AllParams\">\n    <param name=\"%s\" value=\"%s\"/>\n  </component>\n</graph>";
  auto err = [&](const char* n, const char* v) {
    char buf[512];
    std::snprintf(buf, sizeof buf, g, n, v);
    return config_error(buf);
  };
  EXPECT_EQ(err("d", "abc"), "g.xml:3: parameter 'p.d' expects a number, got 'abc'");
  EXPECT_EQ(err("i", "2.5"), "g.xml:3: parameter 'p.i' expects an integer, got '2.5'");
  EXPECT_EQ(err("b", "maybe"), "g.xml:3: parameter 'p.b' expects true or false, got 'maybe'");
  EXPECT_EQ(err("s", "c"), "g.xml:3: parameter 'p.s' expects one of {a, b}, got 'c'");
  EXPECT_EQ(err("v", "1,x"), "g.xml:3: parameter 'p.v' expects comma-separated numbers, got '1,x'");
  EXPECT_EQ(err("d", "nan"), "g.xml:3: parameter 'p.d' expects a number, got 'nan'");
  EXPECT_EQ(err("d", ""), "g.xml:3: parameter 'p.d' expects a number, got ''");
}

TEST(GraphValidation, OutOfRange) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                         "    <param name=\"d\" value=\"1.5\"/>\n  </component>\n</graph>"),
            "g.xml:3: parameter 'p.d' value 1.5 is out of range [0, 1] m");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                         "    <param name=\"i\" value=\"0\"/>\n  </component>\n</graph>"),
            "g.xml:3: parameter 'p.i' value 0 is out of range [1, 10]");
}

TEST(GraphValidation, ParameterSetTwice) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                         "    <param name=\"d\" value=\"0.1\"/>\n    <param name=\"d\" value=\"0.2\"/>\n"
                         "  </component>\n</graph>"),
            "g.xml:4: parameter 'd' set twice (first at g.xml:3)");
}

TEST(GraphValidation, ComponentParamErrorPointsAtTheParameter) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                         "    <param name=\"hi\" value=\"0\"/>\n    <param name=\"lo\" value=\"2\"/>\n"
                         "  </component>\n</graph>"),
            "g.xml:4: parameter 'p.lo': must not exceed hi (0.000000)");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                         "    <param name=\"box.a.width\" value=\"1\"/>\n  </component>\n</graph>"),
            "g.xml:3: parameter 'p.box.a.width': unknown box attribute");
}

TEST(GraphValidation, UnknownPortAndInstance) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n"
                         "  <connect from=\"c.output\" to=\"a.in\"/>\n</graph>"),
            "g.xml:4: component 'c' (Counter) has no output port 'output' (outputs: out)");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n"
                         "  <connect from=\"c.out\" to=\"a.inn\"/>\n</graph>"),
            "g.xml:4: component 'a' (Adder) has no input port 'inn' (inputs: in, feedback)");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <connect from=\"c.out\" to=\"x.in\"/>\n</graph>"),
            "g.xml:3: unknown component 'x'");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n"
                         "  <connect from=\"a.in\" to=\"a.in\"/>\n</graph>"),
            "g.xml:4: port 'a.in' is an input, expected an output");
  EXPECT_EQ(config_error("<graph>\n  <connect from=\"c\" to=\"a.in\"/>\n</graph>"),
            "g.xml:2: attribute 'from' expects 'instance.port', got 'c'");
}

TEST(GraphValidation, PortTypeMismatch) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"k\" type=\"CountSink\"/>\n"
                         "  <connect from=\"c.out\" to=\"k.in\"/>\n</graph>"),
            "g.xml:4: port type mismatch: 'c.out' is Signal, 'k.in' is test::Count");
}

TEST(GraphValidation, UnconnectedRequiredInput) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n</graph>"),
            "g.xml:3: required input 'a.in' (Signal) is not connected");
}

TEST(GraphValidation, InputConnectedTwice) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n"
                         "  <connect from=\"c.out\" to=\"a.in\"/>\n"
                         "  <connect from=\"c.out\" to=\"a.in\"/>\n</graph>"),
            "g.xml:5: input 'a.in' is already connected at g.xml:4 (use <disconnect> first)");
}

TEST(GraphValidation, CycleWithoutDelay) {
  const std::string g = "<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                        "  <component name=\"a\" type=\"Adder\"/>\n"
                        "  <component name=\"b\" type=\"Adder\"/>\n"
                        "  <connect from=\"c.out\" to=\"a.in\"/>\n"
                        "  <connect from=\"a.out\" to=\"b.in\"/>\n"
                        "  <connect from=\"b.out\" to=\"a.feedback\"%s/>\n</graph>";
  char buf[1024];
  std::snprintf(buf, sizeof buf, g.c_str(), "");
  EXPECT_EQ(config_error(buf),
            "g.xml:7: cycle without a delay: b -> a -> b (mark one connection delay=\"1\")");
  std::snprintf(buf, sizeof buf, g.c_str(), " delay=\"1\"");
  EXPECT_EQ(config_error(buf), "");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <component name=\"a\" type=\"Adder\"/>\n"
                         "  <connect from=\"c.out\" to=\"a.in\"/>\n"
                         "  <connect from=\"a.out\" to=\"a.feedback\"/>\n</graph>"),
            "g.xml:5: connection 'a.out' -> 'a.feedback' is a cycle of one component; it needs "
            "delay=\"1\"");
  EXPECT_EQ(config_error("<graph>\n  <connect from=\"c.out\" to=\"a.in\" delay=\"2\"/>\n</graph>"),
            "g.xml:2: attribute 'delay' expects 0 or 1 (ticks), got '2'");
}

TEST(GraphValidation, RateMustDivide) {
  EXPECT_EQ(config_error("<graph rate=\"1000\">\n  <component name=\"c\" type=\"Counter\" rate=\"300\"/>\n</graph>"),
            "g.xml:2: component rate 300 Hz does not divide the graph rate 1000 Hz evenly");
  EXPECT_EQ(config_error("<graph rate=\"1000\">\n  <component name=\"c\" type=\"Counter\" rate=\"2000\"/>\n</graph>"),
            "g.xml:2: component rate 2000 Hz does not divide the graph rate 1000 Hz evenly");
  EXPECT_EQ(config_error("<graph rate=\"-5\">\n</graph>"),
            "g.xml:1: attribute 'rate' expects a positive number, got '-5'");
}

TEST(GraphValidation, DurationOfNoWholeTick) {
  // It would otherwise mean "no duration" (run until a stop), whichever the rate.
  EXPECT_EQ(config_error("<graph duration=\"0.0001\">\n  <component name=\"c\" type=\"Counter\"/>\n</graph>"),
            "g.xml:1: duration 0.0001 s is shorter than one tick at 1000 Hz (0.001 s)");
  EXPECT_EQ(config_error("\n<graph rate=\"1\" duration=\"0.4\">\n  <component name=\"c\" type=\"Counter\"/>\n</graph>"),
            "g.xml:2: duration 0.4 s is shorter than one tick at 1 Hz (1 s)");
  EXPECT_EQ(config_error("<graph rate=\"2\" duration=\"0.4\">\n  <component name=\"c\" type=\"Counter\" rate=\"1\"/>\n</graph>"),
            "");  // 0.8 rounds to one tick
}

TEST(GraphValidation, SetOnUnknownInstance) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <set name=\"d.scale\" value=\"1\"/>\n</graph>"),
            "g.xml:3: <set> names unknown component 'd'");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <set name=\"c.scal\" value=\"1\"/>\n</graph>"),
            "g.xml:3: component 'c' (Counter) has no parameter 'scal' (parameters: scale)");
}

TEST(GraphValidation, MissingAttribute) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\"/>\n</graph>"),
            "g.xml:2: <component> needs attribute 'type'");
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\">\n    <param name=\"scale\"/>\n  </component>\n</graph>"),
            "g.xml:3: <param> needs attribute 'value'");
}

TEST(GraphValidation, LogOfUnknownPort) {
  EXPECT_EQ(config_error("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                         "  <log port=\"c.outt\"/>\n</graph>"),
            "g.xml:3: component 'c' (Counter) has no output port 'outt' (outputs: out)");
}

class IncludeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir("include");
    write_file(dir_ / "base.xml",
               "<graph rate=\"1000\" duration=\"1\">\n"
               "  <component name=\"c\" type=\"Counter\">\n"
               "    <param name=\"scale\" value=\"2\"/>\n"
               "  </component>\n"
               "  <component name=\"a\" type=\"Adder\"/>\n"
               "  <connect from=\"c.out\" to=\"a.in\"/>\n"
               "</graph>\n");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string error(const std::string& xml) {
    write_file(dir_ / "top.xml", xml);
    try {
      Graph g = build_graph(load_graph_file((dir_ / "top.xml").string()), registry());
      configure_graph(g);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(IncludeTest, OverridesAndDisconnect) {
  write_file(dir_ / "top.xml",
             "<graph duration=\"3\">\n"
             "  <include file=\"base.xml\">\n"
             "    <set name=\"c.scale\" value=\"5\"/>\n"
             "  </include>\n"
             "  <component name=\"b\" type=\"Adder\"/>\n"
             "  <disconnect to=\"a.in\"/>\n"
             "  <connect from=\"c.out\" to=\"b.in\"/>\n"
             "  <connect from=\"b.out\" to=\"a.in\"/>\n"
             "</graph>\n");
  GraphSpec spec = load_graph_file((dir_ / "top.xml").string());
  EXPECT_EQ(spec.find("c")->params.at("scale").value, "5");
  EXPECT_EQ(spec.find("c")->params.at("scale").loc.line, 3);
  ASSERT_TRUE(spec.duration_s.has_value());
  EXPECT_EQ(*spec.duration_s, 3.0);  // the includer's attribute wins
  apply_override(spec, "c.scale=7");
  EXPECT_EQ(spec.find("c")->params.at("scale").value, "7");
  Graph g = build_graph(spec, registry());
  ASSERT_EQ(g.instances.size(), 3u);
  EXPECT_EQ(g.instances[0]->name, "c");
  EXPECT_EQ(g.instances[1]->name, "b");
  EXPECT_EQ(g.instances[2]->name, "a");
}

TEST_F(IncludeTest, ErrorsInsideIncludedFileNameThatFile) {
  write_file(dir_ / "bad.xml", "<graph>\n\n  <component name=\"z\" type=\"Nope\"/>\n</graph>\n");
  std::string e = error("<graph>\n  <include file=\"bad.xml\"/>\n</graph>\n");
  EXPECT_THAT(e, HasSubstr("bad.xml:3: unknown component type 'Nope'"));
}

TEST_F(IncludeTest, MissingIncludeAndCycle) {
  EXPECT_THAT(error("<graph>\n  <include file=\"nope.xml\"/>\n</graph>\n"),
              HasSubstr("top.xml:2: included graph '"));
  write_file(dir_ / "loop.xml", "<graph>\n  <include file=\"top.xml\"/>\n</graph>\n");
  EXPECT_THAT(error("<graph>\n\n  <include file=\"loop.xml\"/>\n</graph>\n"),
              HasSubstr("loop.xml:2: include cycle: top.xml -> loop.xml -> top.xml"));
  // The whole chain of a longer cycle, and a file that includes itself said so.
  write_file(dir_ / "b.xml", "<graph>\n  <include file=\"c.xml\"/>\n</graph>\n");
  write_file(dir_ / "c.xml", "<graph>\n  <include file=\"top.xml\"/>\n</graph>\n");
  EXPECT_THAT(error("<graph>\n  <include file=\"b.xml\"/>\n</graph>\n"),
              HasSubstr("c.xml:2: include cycle: top.xml -> b.xml -> c.xml -> top.xml"));
  EXPECT_THAT(error("<graph>\n  <include file=\"top.xml\"/>\n</graph>\n"),
              HasSubstr("top.xml:2: include cycle: top.xml -> top.xml (includes itself)"));
}

TEST_F(IncludeTest, AFileThatIsNoGraphFileSaysWhy) {
  namespace fs = std::filesystem;
  fs::create_directories(dir_ / "adir.xml");
  ASSERT_EQ(::mkfifo((dir_ / "fifo.xml").c_str(), 0644), 0);
  fs::create_symlink(dir_ / "loop2.xml", dir_ / "loop1.xml");
  fs::create_symlink(dir_ / "loop1.xml", dir_ / "loop2.xml");
  fs::create_symlink(dir_ / "gone.xml", dir_ / "dangling.xml");
  for (const auto& [file, why] : std::vector<std::pair<std::string, std::string>>{
           {"adir.xml", "is a directory"},
           {"fifo.xml", "is not a regular file"},
           {"loop1.xml", "is a loop of symbolic links"},
           {"dangling.xml", "is a dangling symbolic link"},
           {"nope.xml", "not found"}}) {
    EXPECT_THAT(error("<graph>\n  <include file=\"" + file + "\"/>\n</graph>\n"),
                HasSubstr("top.xml:2: included graph '" + (dir_ / file).string() + "' " + why));
    try {
      load_graph_file((dir_ / file).string());
      ADD_FAILURE() << file;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), "graph file '" + (dir_ / file).string() + "' " + why);
    }
  }
}

TEST_F(IncludeTest, OneRootElementPerFile) {
  EXPECT_THAT(error("<graph/>\n<graph/>\n"),
              HasSubstr("top.xml:2: a second root element <graph> (a graph file holds one <graph>)"));
}

TEST_F(IncludeTest, SetOnIncludedUnknownParameter) {
  EXPECT_THAT(error("<graph>\n  <include file=\"base.xml\">\n    <set name=\"c.nope\" value=\"1\"/>\n"
                    "  </include>\n</graph>\n"),
              HasSubstr("top.xml:3: component 'c' (Counter) has no parameter 'nope'"));
}

TEST_F(IncludeTest, DisconnectOfUnconnectedInput) {
  EXPECT_THAT(error("<graph>\n  <include file=\"base.xml\"/>\n  <disconnect to=\"a.feedback\"/>\n</graph>\n"),
              HasSubstr("top.xml:3: <disconnect>: input 'a.feedback' is not connected"));
}

TEST(Override, CommandLineErrorsNameTheOption) {
  GraphSpec spec = load_graph_text("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n</graph>",
                                   "g.xml", ".");
  try {
    apply_override(spec, "x.scale=1");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--set x.scale=1: unknown component 'x' (graph has: c)");
  }
  apply_override(spec, "c.scal=1");
  try {
    build_graph(spec, registry());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--set c.scal=1: component 'c' (Counter) has no parameter 'scal' (parameters: scale)");
  }
}

TEST(Parameters, AllKindsParseAndFamilyCollects) {
  Graph g = build_text("<graph>\n  <component name=\"p\" type=\"AllParams\">\n"
                       "    <param name=\"d\" value=\"0.25\"/>\n    <param name=\"i\" value=\"+7\"/>\n"
                       "    <param name=\"b\" value=\"true\"/>\n    <param name=\"s\" value=\"b\"/>\n"
                       "    <param name=\"v\" value=\" 1.5, -2,3e2\"/>\n"
                       "    <param name=\"box.obstacle.height\" value=\"0.04\"/>\n"
                       "  </component>\n</graph>");
  const Interface& io = g.instances[0]->io;
  EXPECT_EQ(*static_cast<double*>(io.find_param("d")->target), 0.25);
  EXPECT_EQ(*static_cast<int*>(io.find_param("i")->target), 7);
  EXPECT_TRUE(*static_cast<bool*>(io.find_param("b")->target));
  EXPECT_EQ(*static_cast<std::string*>(io.find_param("s")->target), "b");
  EXPECT_EQ(*static_cast<std::vector<double>*>(io.find_param("v")->target),
            (std::vector<double>{1.5, -2, 300}));
  auto& fam = *static_cast<std::map<std::string, std::string>*>(io.find_param("box.x")->target);
  EXPECT_EQ(fam.at("obstacle.height"), "0.04");
  // Defaults stay where nothing was set.
  EXPECT_EQ(*static_cast<double*>(io.find_param("hi")->target), 1.0);
}

}  // namespace
