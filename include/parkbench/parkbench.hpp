#pragma once
// Umbrella header: the whole public API of parkbench in one include, one module header each
// (parkbench/<module>.hpp; internals in <module>/detail/ are left out).
#include "parkbench/classic_control.hpp"
#include "parkbench/core.hpp"
#include "parkbench/env.hpp"
#include "parkbench/eval.hpp"
#include "parkbench/generator.hpp"
#include "parkbench/io.hpp"
#include "parkbench/learned.hpp"
#include "parkbench/mpi.hpp"
#include "parkbench/planners.hpp"
#include "parkbench/render.hpp"
#include "parkbench/rl.hpp"
#include "parkbench/score.hpp"
#include "parkbench/train.hpp"
#include "parkbench/trajectory.hpp"
