#pragma once
// Module io in one include: scene, path, TPCAP and config files: JSON with limits, "base" configs,
// field-table JSON, atomic writes.
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/io/tpcap_io.hpp"
