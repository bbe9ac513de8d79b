#pragma once
// The names of the generator's scene families, in the order of generator::Family
// (generator/scene_generator.hpp, whose kFamilyNames are built from these). They live in core,
// not in the generator, because a training config names its scene families and is checked
// without linking the generator, as it is against seed_ranges.hpp's ranges.

namespace parkbench {

inline constexpr const char* kSceneFamilyNames[] = {"rear_in", "head_in", "parallel", "angled"};

}  // namespace parkbench
