// Forwarding header for the sources that still name the problem layer as frdp::cli
// (cmd_frpi.cpp, tests/test_frpi.cpp). The problem layer is analysis/problem.h and
// analysis/run_record.h; the shared flags are cli/problem_options.h.
#pragma once

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "cli/problem_options.h"

namespace frdp::cli {
using analysis::BuildTable;
using analysis::DescribeRun;
using analysis::DescribeSolve;
using analysis::LoadRunProblem;
using analysis::NodeShape;
using analysis::Problem;
using analysis::ProblemArgs;
using analysis::ResolveProblem;
using analysis::WriteResultJson;
}  // namespace frdp::cli
