#pragma once
// Module eval in one include: the planner registry, runs over folders, reports, suites.
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/rank_evaluation.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/eval/suite.hpp"
