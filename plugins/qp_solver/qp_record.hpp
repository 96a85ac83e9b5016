#pragma once
// The qp.record format: a text file, one problem after another, each
//   qp <step> <n> <meq> <mineq>
//   H <n*n numbers, row-major>     g <n>      A <meq*n, row-major>   b <meq>
//   C <mineq*n, row-major>         d <mineq>  lb <n>   ub <n>  (inf / -inf for no bound)
//   x <status> <iterations> <n numbers>
// every keyword on its own line, numbers in shortest round-trip form (exact).

#include <cstdio>
#include <string>
#include <vector>

#include "wbc/types/qp.hpp"

namespace wbc {

void write_qp_record(std::FILE* f, const QpProblem& p, const QpSolution& s);
struct RecordedQp {
  QpProblem problem;
  QpSolution solution;
};
// Throws std::runtime_error naming the file and line on malformed input.
std::vector<RecordedQp> read_qp_records(const std::string& path);

}  // namespace wbc
