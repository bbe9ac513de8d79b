// to_json / from_json of every config struct with a field table: one line per struct, the
// fields themselves are in the struct's own header (core/field_table.hpp explains the table).
#include "parkbench/config/config_json.hpp"
#include "parkbench/io/field_json.hpp"

namespace parkbench {
PARKBENCH_FIELD_TABLE_JSON(VehicleParams)
PARKBENCH_FIELD_TABLE_JSON(ActionSet)
PARKBENCH_FIELD_TABLE_JSON(CollisionConfig)
PARKBENCH_FIELD_TABLE_JSON(LoaderConfig)
PARKBENCH_FIELD_TABLE_JSON(RewardConfig)
PARKBENCH_FIELD_TABLE_JSON(ObservationConfig)
PARKBENCH_FIELD_TABLE_JSON(EnvConfig)
PARKBENCH_FIELD_TABLE_JSON(HybridAStarConfig)
PARKBENCH_FIELD_TABLE_JSON(PrimitiveSearchConfig)
PARKBENCH_FIELD_TABLE_JSON(OmplPlannerConfig)
PARKBENCH_FIELD_TABLE_JSON(ActionChunkingConfig)
PARKBENCH_FIELD_TABLE_JSON(CurriculumStage)
PARKBENCH_FIELD_TABLE_JSON(RolloutConfig)
PARKBENCH_FIELD_TABLE_JSON(CurriculumConfig)
PARKBENCH_FIELD_TABLE_JSON(RlPlannerConfig)
PARKBENCH_FIELD_TABLE_JSON(RlSearchConfig)
PARKBENCH_FIELD_TABLE_JSON(AutoCurriculumConfig)
namespace rl {
PARKBENCH_FIELD_TABLE_JSON(GeneratedScenes)
PARKBENCH_FIELD_TABLE_JSON(SceneSources)
PARKBENCH_FIELD_TABLE_JSON(ValidationConfig)
PARKBENCH_FIELD_TABLE_JSON(ExpertConfig)
PARKBENCH_FIELD_TABLE_JSON(DaggerConfig)
PARKBENCH_FIELD_TABLE_JSON(NetworkConfig)
PARKBENCH_FIELD_TABLE_JSON(PpoConfig)
PARKBENCH_FIELD_TABLE_JSON(TrainConfig)
}  // namespace rl
}  // namespace parkbench
