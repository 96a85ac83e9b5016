#include "qp_record.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wbc {

namespace {

void put(std::FILE* f, const char* key, const double* v, long count) {
  std::fputs(key, f);
  char buf[40];
  for (long i = 0; i < count; ++i) {
    buf[0] = ' ';
    char* end;
    if (std::isinf(v[i])) end = std::copy_n(v[i] > 0 ? " inf" : " -inf", v[i] > 0 ? 4 : 5, buf);
    else end = std::to_chars(buf + 1, buf + sizeof buf, v[i]).ptr;
    std::fwrite(buf, 1, end - buf, f);
  }
  std::fputc('\n', f);
}

void put_rowmajor(std::FILE* f, const char* key, const Eigen::MatrixXd& m) {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  put(f, key, r.data(), r.size());
}

}  // namespace

void write_qp_record(std::FILE* f, const QpProblem& p, const QpSolution& s) {
  std::fprintf(f, "qp %llu %d %d %d\n", static_cast<unsigned long long>(p.step), p.n(),
               static_cast<int>(p.b.size()), static_cast<int>(p.d.size()));
  put_rowmajor(f, "H", p.H);
  put(f, "g", p.g.data(), p.g.size());
  put_rowmajor(f, "A", p.A);
  put(f, "b", p.b.data(), p.b.size());
  put_rowmajor(f, "C", p.C);
  put(f, "d", p.d.data(), p.d.size());
  put(f, "lb", p.lb.data(), p.lb.size());
  put(f, "ub", p.ub.data(), p.ub.size());
  std::fprintf(f, "x %d %d", static_cast<int>(s.status), s.iterations);
  put(f, "", s.x.data(), s.x.size());
}

std::vector<RecordedQp> read_qp_records(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<RecordedQp> out;
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + what); };
  auto numbers = [&](const char* key, long count, double* dst) {
    if (!std::getline(in, line)) fail(std::string("missing ") + key);
    ++lineno;
    std::istringstream ss(line);
    std::string k;
    ss >> k;
    if (k != key) fail(std::string("expected ") + key + ", got '" + k + "'");
    for (long i = 0; i < count; ++i) {
      std::string tok;
      if (!(ss >> tok)) fail(std::string("too few numbers after ") + key);
      dst[i] = tok == "inf" ? INFINITY : tok == "-inf" ? -INFINITY : std::stod(tok);
    }
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::istringstream hs(line);
    std::string k;
    unsigned long long step;
    int n, meq, mineq;
    if (!(hs >> k >> step >> n >> meq >> mineq) || k != "qp") fail("expected 'qp STEP N MEQ MINEQ'");
    RecordedQp r;
    r.problem.resize(n, meq, mineq, 0);
    r.problem.step = step;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(n, n);
    numbers("H", n * n, m.data());
    r.problem.H = m;
    numbers("g", n, r.problem.g.data());
    m.resize(meq, n);
    numbers("A", meq * n, m.data());
    r.problem.A = m;
    numbers("b", meq, r.problem.b.data());
    m.resize(mineq, n);
    numbers("C", mineq * n, m.data());
    r.problem.C = m;
    numbers("d", mineq, r.problem.d.data());
    numbers("lb", n, r.problem.lb.data());
    numbers("ub", n, r.problem.ub.data());
    if (!std::getline(in, line)) fail("missing x");
    ++lineno;
    std::istringstream xs(line);
    int status, iters;
    if (!(xs >> k >> status >> iters) || k != "x") fail("expected 'x STATUS ITERATIONS ...'");
    r.solution.status = static_cast<QpStatus>(status);
    r.solution.iterations = iters;
    r.solution.x.resize(n);
    for (int i = 0; i < n; ++i) {
      std::string tok;
      if (!(xs >> tok)) fail("too few numbers after x");
      r.solution.x[i] = std::stod(tok);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace wbc
