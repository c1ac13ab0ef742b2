// Trajectory and event CSVs (docs/conventions.md §6).
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "carom/physics/evolve.h"
#include "carom/physics/sample.h"

namespace carom {

// t,ball,x,y,vx,vy,wx,wy,wz,phase — one row per frame and ball.
void writeTrajectoryCsv(std::ostream& out, const std::vector<std::string>& ids, const std::vector<Frame>& frames);
// t,type,ball,other,x,y,diamond — one row per event.
void writeEventsCsv(std::ostream& out, const Simulation& shot);

}  // namespace carom
