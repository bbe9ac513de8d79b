#pragma once
// Module score in one include: judging a path: success criteria, metrics, perturbed scenes.
#include "parkbench/score/metrics.hpp"
#include "parkbench/score/perturbation.hpp"
