// The core library alone (no file formats): plans the built-in demo site's jobs for Thor and
// prints one line per job: its name, the status and the length in metres.
#include <cstdio>
#include <sitenav/grid/demo_site.hpp>
#include <sitenav/planning/planner.hpp>

int main() {
  const sitenav::Planner planner(sitenav::demoSite(), sitenav::VehicleParams{});
  int failed = 0;
  for (const sitenav::DemoTask& task : sitenav::demoTasks()) {
    const sitenav::PlanResult r = planner.plan(task.start, task.goal);
    std::printf("%s %s %.3f\n", task.name, sitenav::toString(r.status), r.stats.length_m);
    failed += r ? 0 : 1;
  }
  return failed == 0 ? 0 : 1;
}
