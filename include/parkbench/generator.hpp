#pragma once
// Module generator in one include: procedural scenes, each proven solvable.
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_mirror.hpp"
#include "parkbench/generator/scene_stats.hpp"
#include "parkbench/generator/scene_stream.hpp"
#include "parkbench/generator/solvability.hpp"
