#include "carom/io/trajectory_csv.h"

#include <cstdio>

#include "carom/core/format.h"

namespace carom {

// every number with 10 significant digits (0.1 nm on the table, far below any measurement)
void writeTrajectoryCsv(std::ostream& out, const std::vector<std::string>& ids, const std::vector<Frame>& frames) {
  out << "t,ball,x,y,vx,vy,wx,wy,wz,phase\n";
  for (const Frame& f : frames)
    for (size_t i = 0; i < f.balls.size(); ++i) {
      const BallState& b = f.balls[i];
      out << fmtSig(f.t, 10) << ',' << ids[i] << ',' << fmtSig(b.p.x(), 10) << ',' << fmtSig(b.p.y(), 10) << ','
          << fmtSig(b.v.x(), 10) << ',' << fmtSig(b.v.y(), 10) << ',' << fmtSig(b.w.x(), 10) << ','
          << fmtSig(b.w.y(), 10) << ',' << fmtSig(b.w.z(), 10) << ',' << phaseName(b.phase) << '\n';
    }
}

void writeEventsCsv(std::ostream& out, const Simulation& shot) {
  out << "t,type,ball,other,x,y,diamond\n";
  for (const Event& e : shot.events) {
    out << fmtSig(e.t, 10) << ',' << eventTypeName(e.type) << ',' << shot.ids[size_t(e.ball)] << ',';
    if (e.type == EventType::BallBall) out << shot.ids[size_t(e.other)];
    else if (e.type == EventType::BallCushion) out << cushionName(e.cushion);
    out << ',' << fmtSig(e.p.x(), 10) << ',' << fmtSig(e.p.y(), 10) << ',';
    if (e.type == EventType::BallCushion) out << fmtSig(e.diamond, 10);
    out << '\n';
  }
}

}  // namespace carom
