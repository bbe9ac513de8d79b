// progress.csv's layout: names and printed values come from one column table, so a header and
// its rows always agree, and the file's bytes stay what the readers (parkbench_curve, scripts/)
// and committed run records expect.
#include <algorithm>
#include <catch2/catch.hpp>
#include <string>

#include "parkbench/rl/callbacks.hpp"

using namespace parkbench::rl;

namespace {
TrainProgress hand_progress() {
  TrainProgress p;
  p.update = 23031;
  p.env_steps = 93847468;
  p.stage = 2;
  p.promoted = true;
  p.steps_per_s = 21652.44;
  p.eta_s = 2593.04;
  p.elapsed_s = 12.345;
  p.episodes = 1234567;
  p.success_rate = 0.91;
  p.window = 200;
  p.rollout_episodes = 31;
  p.mean_return = -1.527;
  p.mean_length = 294.25;
  p.ppo.policy_loss = -0.0221;
  p.ppo.value_loss = 0.3429;
  p.ppo.entropy_loss = -2.257;
  p.ppo.approx_kl = 0.01355;
  p.ppo.clip_fraction = 0.113;
  p.ppo.explained_variance = 0.75;
  p.ppo.grad_norm = 0.123456;
  p.ppo.loss = 1.5;
  p.groups.push_back({"a/easy", 3, 0.5, 40, 0.25, true, false});
  p.validation.ran = true;
  p.validation.update = 23000;
  p.validation.success_rate = 0.855;
  p.validation.group_success = {0.9, 0.8};
  p.validation.best_success = 0.895;
  p.validation.best_update = 15600;
  return p;
}
}  // namespace

TEST_CASE("progress.csv: a row prints every column by hand value", "[progress]") {
  const TrainProgress p = hand_progress();
  CHECK(progress_csv_header({"a/easy"}, {"rear_in", "real_lot"}, true) ==
        "update,env_steps,stage,promoted,steps_per_s,eta_s,elapsed_s,episodes,success_rate,"
        "window,rollout_episodes,mean_return,mean_length,policy_loss,value_loss,entropy,"
        "approx_kl,clip_fraction,explained_variance,grad_norm,loss,a/easy:stage,a/easy:success,"
        "a/easy:share,val_update,val_success,val_best,val_best_update,val:rear_in,val:real_lot");
  CHECK(progress_csv_row(p, true) ==
        "23031,93847468,2,1,21652.4,2593.0,12.35,1234567,0.9100,200,31,-1.52700,294.25,-0.0221,"
        "0.3429,2.257,0.01355,0.11300,0.75000,0.12346,1.5,3,0.5000,0.2500,23000,0.8550,0.8950,"
        "15600,0.9000,0.8000");
  // Without validation the row stops after the group columns, as the header does.
  CHECK(progress_csv_row(p, false) ==
        "23031,93847468,2,1,21652.4,2593.0,12.35,1234567,0.9100,200,31,-1.52700,294.25,-0.0221,"
        "0.3429,2.257,0.01355,0.11300,0.75000,0.12346,1.5,3,0.5000,0.2500");
}

TEST_CASE("progress.csv: header and row have as many columns", "[progress]") {
  TrainProgress p = hand_progress();
  auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  CHECK(columns(progress_csv_header({"a/easy"}, {"rear_in", "real_lot"}, true)) ==
        columns(progress_csv_row(p, true)));
  p.groups.clear();
  CHECK(columns(progress_csv_header()) == columns(progress_csv_row(p)));
}
