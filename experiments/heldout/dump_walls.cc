// Prints the walls lrfcal's own reader (LoadMap) makes of a map file, one
// "x1,y1,x2,y2" line each (metres), for comparing with the independent
// reading (independent_walls.py). Exit 2 and the error on stderr when
// LoadMap refuses the file. Linked against an existing lrfcal build's
// liblrfcal_core.a (run_heldout.sh builds it); it changes nothing in lrfcal.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/map.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dump_walls MAP\n");
    return 2;
  }
  try {
    std::vector<std::string> warnings;
    lrfcal::Map map = lrfcal::LoadMap(argv[1], &warnings);
    for (const lrfcal::Segment& s : map.segments()) {
      std::printf("%.9g,%.9g,%.9g,%.9g\n", s.a.x(), s.a.y(), s.b.x(), s.b.y());
    }
    for (const std::string& w : warnings)
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
