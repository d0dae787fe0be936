#include "trajectory_log/state_record.h"

namespace rilo::trajlog {

env::StateRecord StateRecordOf(const Trajectory& trajectory) {
  env::StateRecord states;
  states.layout_width = trajectory.layout().width();
  states.layout_height = trajectory.layout().height();
  states.layout_cells = trajectory.layout().cells();
  states.positions = {trajectory.positions().data(),
                      static_cast<size_t>(trajectory.positions_size())};
  return states;
}

}  // namespace rilo::trajlog
