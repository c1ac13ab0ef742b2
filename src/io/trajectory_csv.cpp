#include "carom/io/trajectory_csv.h"

#include <cstdio>

namespace carom {
namespace {
// shortest round-trip text for a double
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}
}  // namespace

void writeTrajectoryCsv(std::ostream& out, const std::vector<std::string>& ids,
                        const std::vector<Frame>& frames) {
  out << "t,ball,x,y,vx,vy,wx,wy,wz,phase\n";
  for (const Frame& f : frames)
    for (size_t i = 0; i < f.balls.size(); ++i) {
      const BallState& b = f.balls[i];
      out << num(f.t) << ',' << ids[i] << ',' << num(b.p.x()) << ',' << num(b.p.y()) << ','
          << num(b.v.x()) << ',' << num(b.v.y()) << ',' << num(b.w.x()) << ',' << num(b.w.y())
          << ',' << num(b.w.z()) << ',' << phaseName(b.phase) << '\n';
    }
}

void writeEventsCsv(std::ostream& out, const Shot& shot) {
  out << "t,type,ball,other,x,y,diamond\n";
  for (const Event& e : shot.events) {
    out << num(e.t) << ',' << eventTypeName(e.type) << ',' << shot.ids[size_t(e.ball)] << ',';
    if (e.type == EventType::BallBall) out << shot.ids[size_t(e.other)];
    else if (e.type == EventType::BallCushion) out << cushionName(e.cushion);
    out << ',' << num(e.p.x()) << ',' << num(e.p.y()) << ',';
    if (e.type == EventType::BallCushion) out << num(e.diamond);
    out << '\n';
  }
}

}  // namespace carom
