#pragma once
// Module train in one include: the training pipeline of parkbench_train: scene sets, the expert,
// cloning, DAgger rounds.
#include "parkbench/train/dagger_rounds.hpp"
#include "parkbench/train/demonstration_search.hpp"
#include "parkbench/train/expert_phases.hpp"
#include "parkbench/train/scene_cache.hpp"
#include "parkbench/train/training_scenes.hpp"
