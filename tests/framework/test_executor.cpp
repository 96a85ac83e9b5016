// Execution order, rates, delayed edges, stop requests, failures, determinism and the absence of
// heap allocation per tick.
#include <atomic>
#include <cstdlib>
#include <new>

#include "executor/executor.hpp"
#include "support/test_util.hpp"

// Counts every global operator new in this process (plugins included) while armed.
#include "support/counting_new.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

const double* channel(Graph& g, const std::string& inst, const std::string& port) {
  const PortSpec* p = g.find(inst)->io.find_port(port);
  return static_cast<const Signal*>(p->output_value)->v.data();
}
long long count(Graph& g, const std::string& inst) {
  return static_cast<const Count*>(g.find(inst)->io.find_port("count")->output_value)->n;
}

TEST(Executor, TopologicalOrderRegardlessOfDeclarationOrder) {
  // Declared downstream first: b reads a which reads c. In order c, a, b each sees this tick's value.
  Graph g = build_text(R"(<graph>
  <component name="b" type="Adder"><param name="offset" value="100"/></component>
  <component name="a" type="Adder"><param name="offset" value="10"/></component>
  <component name="c" type="Counter"/>
  <connect from="a.out" to="b.in"/>
  <connect from="c.out" to="a.in"/>
</graph>)");
  ASSERT_EQ(g.instances[0]->name, "c");
  ASSERT_EQ(g.instances[1]->name, "a");
  ASSERT_EQ(g.instances[2]->name, "b");
  Executor ex(g, {});
  ex.start();
  for (int i = 0; i < 5; ++i) ex.step();
  EXPECT_EQ(channel(g, "c", "out")[0], 5.0);
  EXPECT_EQ(channel(g, "b", "out")[0], 115.0);  // no stale value anywhere in the chain
  ex.stop();
}

TEST(Executor, RateDividers) {
  Graph g = build_text(R"(<graph rate="1000">
  <component name="fast" type="Counter"/>
  <component name="slow" type="Counter" rate="250"/>
  <component name="a" type="Adder" rate="500"/>
  <connect from="slow.out" to="a.in"/>
</graph>)");
  EXPECT_EQ(g.find("slow")->divider, 4);
  Executor ex(g, {});
  ex.start();
  ex.run(10);  // ticks 0..9
  EXPECT_EQ(ex.ticks(), 10u);
  EXPECT_EQ(channel(g, "fast", "out")[0], 10.0);
  EXPECT_EQ(channel(g, "slow", "out")[0], 3.0);  // ticks 0, 4, 8
  EXPECT_EQ(channel(g, "slow", "out")[1], 8.0);  // last update at tick 8
  EXPECT_EQ(count(g, "a"), 5);                    // ticks 0, 2, 4, 6, 8
  EXPECT_DOUBLE_EQ(ex.sim_time(), 0.010);
}

TEST(Executor, DelayedEdgeReadsPreviousTick) {
  // a.out = c.out + b.out(previous tick); b.out = a.out. With c = 1, 2, 3 ...: a_k = c_k + a_{k-1}.
  Graph g = build_text(R"(<graph>
  <component name="c" type="Counter"/>
  <component name="a" type="Adder"/>
  <component name="b" type="Adder"/>
  <connect from="c.out" to="a.in"/>
  <connect from="a.out" to="b.in"/>
  <connect from="b.out" to="a.feedback" delay="1"/>
</graph>)");
  Executor ex(g, {});
  ex.start();
  double expected = 0;
  for (int k = 1; k <= 6; ++k) {
    ex.step();
    expected += k;
    EXPECT_EQ(channel(g, "a", "out")[0], expected) << "tick " << k;
  }
}

TEST(Executor, AboutToWaitPreparesTheComponentsBeforeOnceEach) {
  // Order: early, waiter, late. The waiter calls about_to_wait twice per update: `early` (updated
  // before it in this tick) is prepared once per tick, `late` (not yet updated) never.
  Graph g = build_text(R"(<graph>
  <component name="early" type="Preparer"/>
  <component name="w" type="Waiter"><param name="calls" value="2"/></component>
  <component name="late" type="Preparer"/>
  <connect from="early.out" to="w.in"/>
  <connect from="w.out" to="late.in"/>
</graph>)");
  ASSERT_EQ(g.instances[1]->name, "w");
  Executor ex(g, {});
  ex.start();
  ex.run(5);
  EXPECT_EQ(channel(g, "early", "out")[0], 5.0);  // updates
  EXPECT_EQ(channel(g, "early", "out")[1], 5.0);  // prepares: one per update
  EXPECT_EQ(channel(g, "early", "out")[2], 0.0);  // none before an update or twice after one
  EXPECT_EQ(channel(g, "late", "out")[0], 5.0);
  EXPECT_EQ(channel(g, "late", "out")[1], 0.0);
}

TEST(Executor, WithoutAWaitNothingIsPrepared) {
  Graph g = build_text(R"(<graph>
  <component name="early" type="Preparer"/>
  <component name="w" type="Waiter"><param name="calls" value="0"/></component>
  <connect from="early.out" to="w.in"/>
</graph>)");
  Executor ex(g, {});
  ex.start();
  ex.run(5);
  EXPECT_EQ(channel(g, "early", "out")[0], 5.0);
  EXPECT_EQ(channel(g, "early", "out")[1], 0.0);
}

// The plant first, the components after it reading it: with --threads 2 its prepare runs on the
// second thread while they update.
const char* kPlantGraph = R"(<graph>
  <component name="p" type="PlantPreparer"/>
  <component name="a" type="Adder"/>
  <component name="b" type="Adder"/>
  <connect from="p.out" to="a.in"/>
  <connect from="a.out" to="b.in"/>
  <connect from="b.out" to="p.in" delay="1"/>
</graph>)";

// Runs `xml` for 300 ticks with `threads`: the channels `record` (instance, index in its "out")
// after every tick; `check(g)` on the graph after the last one, before stop().
template <class Check>
std::vector<double> run_300(const char* xml, int threads, const std::vector<std::pair<const char*, int>>& record,
                            Check check) {
  std::vector<double> values;
  Graph g = build_text(xml);
  ExecutorOptions o;
  o.threads = threads;
  Executor ex(g, o);
  ex.start();
  for (int k = 0; k < 300; ++k) {
    ex.step();
    for (const auto& [inst, index] : record) values.push_back(channel(g, inst, "out")[index]);
  }
  check(g);
  EXPECT_EQ(ex.stop(), "");
  return values;
}

TEST(Executor, TwoThreadsPrepareThePlantOnTheOtherThreadWithTheSameBits) {
  std::vector<double> states[2];
  for (int threads : {1, 2})
    states[threads - 1] = run_300(kPlantGraph, threads, {{"p", 4}}, [&](Graph& g) {
      const double* out = channel(g, "p", "out");
      EXPECT_EQ(out[0], 300.0);
      // Each update but the first was prepared for, on the other thread, never while it ran.
      EXPECT_EQ(out[1], threads == 2 ? 299.0 : 0.0);
      EXPECT_EQ(out[2], threads == 2 ? 299.0 : 0.0);
      EXPECT_EQ(out[3], 0.0);
    });
  ASSERT_EQ(states[0].size(), 300u);
  EXPECT_TRUE(states[0] == states[1]);  // bit for bit
  EXPECT_NE(states[0][299], states[0][298]);
}

TEST(Executor, TwoThreadsAndAWaitPrepareOncePerUpdate) {
  // A link waiting on I/O after the plant (about_to_wait) finds its prepare already under way.
  Graph g = build_text(R"(<graph>
  <component name="p" type="PlantPreparer"/>
  <component name="w" type="Waiter"><param name="calls" value="2"/></component>
  <connect from="p.out" to="w.in"/>
</graph>)");
  ExecutorOptions o;
  o.threads = 2;
  Executor ex(g, o);
  ex.start();
  ex.run(50);
  EXPECT_EQ(channel(g, "p", "out")[1], 49.0);
  EXPECT_EQ(channel(g, "p", "out")[2], 49.0);
  EXPECT_EQ(ex.stop(), "");
}

TEST(Executor, APrepareFailureOnTheOtherThreadNamesTheInstance) {
  Graph g = build_text(R"(<graph>
  <component name="p" type="PlantPreparer"><param name="fail_prepare_at" value="5"/></component>
  <component name="a" type="Adder"/>
  <connect from="p.out" to="a.in"/>
</graph>)");
  ExecutorOptions o;
  o.threads = 2;
  Executor ex(g, o);
  ex.start();
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(ex.step());
  // The prepare after the 5th update threw on the helper; the 6th tick reports it.
  try {
    ex.step();
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_STREQ(e.what(), "component 'p' (PlantPreparer) failed in prepare_next_update: prepare failed on purpose");
  }
  EXPECT_EQ(ex.stop(), "");
  ExecutorOptions bad;
  bad.threads = 3;
  try {
    Executor ex3(g, bad);
    FAIL() << "threads=3 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--threads: expects 1 or 2, got 3");
  }
}

// A component whose early input is the plant's: with two threads it and `b` after it are the
// tick's second stage, on the second thread; its early_update() starts once the plant has
// updated, while `a` updates, and its update() once `a` is done; the plant's prepare runs on the
// main thread meanwhile. The same bits with one thread, where early_update() comes right before
// update().
const char* kEarlyGraph = R"(<graph>
  <component name="p" type="PlantPreparer"/>
  <component name="a" type="Adder"/>
  <component name="s" type="EarlySplitter"/>
  <component name="b" type="Adder"/>
  <connect from="p.out" to="a.in"/>
  <connect from="p.out" to="s.in"/>
  <connect from="a.out" to="s.late"/>
  <connect from="s.out" to="b.in"/>
  <connect from="b.out" to="p.in" delay="1"/>
</graph>)";

TEST(Executor, TwoThreadsRunEarlyUpdatesOnTheOtherThreadWithTheSameBits) {
  std::vector<double> states[2];
  for (int threads : {1, 2})
    states[threads - 1] = run_300(kEarlyGraph, threads, {{"p", 4}, {"s", 5}}, [&](Graph& g) {
      const double* out = channel(g, "s", "out");
      EXPECT_EQ(out[0], 300.0);
      EXPECT_EQ(out[1], 300.0);                       // one early update per update
      EXPECT_EQ(out[2], threads == 2 ? 300.0 : 0.0);  // on the second thread
      EXPECT_EQ(out[3], 0.0);  // each saw this tick's input, once, in time, on update()'s thread
      EXPECT_EQ(out[4], 0.0);  // never during an update
      const double* plant = channel(g, "p", "out");
      EXPECT_EQ(plant[1], threads == 2 ? 299.0 : 0.0);  // prepared for each update but the first,
      EXPECT_EQ(plant[2], 0.0);                         // on its own thread,
      EXPECT_EQ(plant[3], 0.0);                         // never during one
    });
  ASSERT_EQ(states[0].size(), 600u);
  EXPECT_TRUE(states[0] == states[1]);  // bit for bit
}

TEST(Executor, EarlyUpdatesFollowRatesAndDelayedInputs) {
  // s updates every second tick; its early input comes through a delay (ready at the tick's
  // start), or straight from a producer at a third of the base rate, which it then waits for on
  // the ticks both update. Once per update, in time, with either thread count.
  for (const char* edge : {R"(<component name="c" type="Counter"/>
  <connect from="c.out" to="s.in" delay="1"/>)",
                           R"(<component name="c" type="Counter" rate="333.3333333333333"/>
  <connect from="c.out" to="s.in"/>
  <connect from="c.out" to="s.late"/>)"})
    for (int threads : {1, 2}) {
      Graph g = build_text(std::string(R"(<graph rate="1000">
  <component name="s" type="EarlySplitter" rate="500"/>
  )") + edge + "\n</graph>");
      ExecutorOptions o;
      o.threads = threads;
      Executor ex(g, o);
      ex.start();
      ex.run(101);
      const double* out = channel(g, "s", "out");
      EXPECT_EQ(out[0], 51.0);
      EXPECT_EQ(out[1], 51.0);
      EXPECT_EQ(out[3], 0.0);
      EXPECT_EQ(out[4], 0.0);
      EXPECT_EQ(ex.stop(), "");
    }
}

TEST(Executor, AnEarlyUpdateOrSecondStageFailureNamesTheInstanceWithEitherThreadCount) {
  for (const char* which : {"fail_early_at", "fail_update_at"})
    for (int threads : {1, 2}) {
      Graph g = build_text(std::string(R"(<graph>
  <component name="p" type="PlantPreparer"/>
  <component name="a" type="Adder"/>
  <component name="s" type="EarlySplitter"><param name=")") + which + R"(" value="5"/></component>
  <connect from="p.out" to="a.in"/>
  <connect from="p.out" to="s.in"/>
  <connect from="a.out" to="s.late"/>
</graph>)");
      ExecutorOptions o;
      o.threads = threads;
      Executor ex(g, o);
      ex.start();
      for (int k = 0; k < 5; ++k) ASSERT_TRUE(ex.step());
      try {
        ex.step();
        FAIL() << "no error";
      } catch (const RunError& e) {
        EXPECT_STREQ(e.what(), std::string(which) == "fail_early_at"
                                   ? "component 's' (EarlySplitter) failed in early_update at t=0.005 s: early update failed on purpose"
                                   : "component 's' (EarlySplitter) failed in update at t=0.005 s: update failed on purpose");
      }
      EXPECT_EQ(ex.stop(), "");
    }
}

TEST(Executor, EarlyIsForInputs) {
  struct BadEarly : Component {
    Output<Signal> out;
    void declare(Interface& io) override { io.output("out", out).early(); }
    void update(const Tick&) override {}
  } c;
  Interface io;
  try {
    c.declare(io);
    FAIL() << "early() on an output accepted";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "port 'out': early() is for inputs");
  }
}

TEST(Executor, TwoThreadsNoHeapAllocationPerTick) {
  Graph g = build_text(kEarlyGraph);
  ExecutorOptions o;
  o.threads = 2;
  Executor ex(g, o);
  ex.start();
  ex.step();
  g_allocs = 0;
  g_count_allocs = true;
  for (int i = 0; i < 5000; ++i) ex.step();
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0) << "heap allocations during 5000 ticks";
  EXPECT_EQ(ex.stop(), "");
}

TEST(Executor, StopRequestEndsRun) {
  Graph g = build_text(R"(<graph>
  <component name="c" type="Counter"/>
  <component name="a" type="Adder"/>
  <component name="k" type="CountSink"><param name="stop_at" value="7"/></component>
  <connect from="c.out" to="a.in"/>
  <connect from="a.count" to="k.in"/>
</graph>)");
  Executor ex(g, {});
  ex.start();
  ex.run(0);
  EXPECT_EQ(ex.ticks(), 7u);
  EXPECT_STREQ(ex.stop_reason(), "count reached");
}

TEST(Executor, UpdateFailureNamesTheInstance) {
  Graph g = build_text(R"(<graph>
  <component name="boom" type="Thrower">
    <param name="fail_in" value="update"/><param name="at_tick" value="3"/>
  </component>
</graph>)");
  Executor ex(g, {});
  ex.start();
  try {
    ex.run(100);
    FAIL() << "no exception";
  } catch (const RunError& e) {
    EXPECT_STREQ(e.what(),
                 "component 'boom' (Thrower) failed in update at t=0.003 s: deliberate update failure");
  }
  EXPECT_EQ(ex.ticks(), 3u);
  EXPECT_EQ(ex.stop(), "");
}

TEST(Executor, ConfigureAndStartFailuresNameTheInstance) {
  try {
    build_text("<graph>\n  <component name=\"x\" type=\"Thrower\">\n"
               "    <param name=\"fail_in\" value=\"configure\"/>\n  </component>\n</graph>");
    FAIL();
  } catch (const RunError& e) {
    EXPECT_STREQ(e.what(), "component 'x' (Thrower) failed in configure: deliberate configure failure");
  }
  Graph g = build_text("<graph>\n  <component name=\"c\" type=\"Counter\"/>\n"
                       "  <component name=\"y\" type=\"Thrower\">\n"
                       "    <param name=\"fail_in\" value=\"start\"/>\n  </component>\n</graph>");
  Executor ex(g, {});
  EXPECT_THROW(
      {
        try {
          ex.start();
        } catch (const RunError& e) {
          EXPECT_STREQ(e.what(), "component 'y' (Thrower) failed in start: deliberate start failure");
          throw;
        }
      },
      RunError);
  EXPECT_EQ(ex.stop(), "");  // stops the one that started
}

TEST(Executor, NoHeapAllocationPerTick) {
  Graph g = build_text(R"(<graph>
  <component name="c" type="Counter"/>
  <component name="a" type="Adder" rate="500"/>
  <component name="b" type="Adder"/>
  <component name="k" type="CountSink"/>
  <connect from="c.out" to="a.in"/>
  <connect from="a.out" to="b.in"/>
  <connect from="b.out" to="a.feedback" delay="1"/>
  <connect from="b.count" to="k.in"/>
</graph>)");
  auto dir = temp_dir("alloc_log");
  PortLogger logger(dir.string(), g.logged);
  ExecutorOptions o;
  o.logger = &logger;
  Executor ex(g, o);
  ex.start();
  ex.step();  // first tick may touch lazily initialised state
  g_allocs = 0;
  g_count_allocs = true;
  for (int i = 0; i < 5000; ++i) ex.step();
  g_count_allocs = false;
  logger.finish();
  EXPECT_EQ(g_allocs.load(), 0) << "heap allocations during 5000 ticks";
  EXPECT_EQ(ex.ticks(), 5001u);
  std::filesystem::remove_all(dir);
}

TEST(Executor, AllocationCounterWorks) {
  // Guards the test above: the counting operator new does see allocations.
  g_allocs = 0;
  g_count_allocs = true;
  auto* v = new std::vector<int>(100);
  g_count_allocs = false;
  delete v;
  EXPECT_GE(g_allocs.load(), 1);
}

TEST(Executor, DeterministicLogs) {
  const std::string xml = R"(<graph>
  <component name="c" type="Counter"><param name="scale" value="0.1"/></component>
  <component name="a" type="Adder"><param name="offset" value="0.3"/></component>
  <component name="b" type="Adder"/>
  <connect from="c.out" to="a.in"/>
  <connect from="a.out" to="b.in"/>
  <connect from="b.out" to="a.feedback" delay="1"/>
</graph>)";
  std::string first;
  for (int run = 0; run < 2; ++run) {
    Graph g = build_text(xml);
    auto dir = temp_dir("det" + std::to_string(run));
    {
      PortLogger logger(dir.string(), g.logged);
      ExecutorOptions o;
      o.logger = &logger;
      Executor ex(g, o);
      ex.start();
      ex.run(2000);
      ex.stop();
    }
    std::string text = read_file(dir / "b.out.csv") + read_file(dir / "a.count.csv");
    EXPECT_GT(text.size(), 2000u * 4);
    if (run == 0) first = text;
    else EXPECT_EQ(text, first);
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
