#ifndef LRFCAL_PLOT_NETWORK_PLOT_H_
#define LRFCAL_PLOT_NETWORK_PLOT_H_

#include <string>

#include "core/map.h"
#include "plot/plot.h"
#include "solvers/network.h"

namespace lrfcal {

struct NetworkPlotContext {
  std::string title;
  // Draw each sensor's beam end points at its estimate, in its colour:
  // which walls each sensor sees.
  bool draw_beams = true;
};

// The colour of the 'index'-th sensor of a network plot: the Okabe-Ito
// colours but vermillion (kept for failures), in turn.
Rgb NetworkSensorColour(int index);

// The overview `lrfcal network --plot_dir` writes: the walls, and for every
// sensor with a pose its beam end points and its estimate (an arrow in the
// sensor's colour, labelled with its name, and its status when it is
// ambiguous or degenerate; an ambiguous sensor's rival poses as hollow
// arrows). A failed sensor is a vermillion cross labelled 'name: FAILED'
// at its guessed position, when it has one. The legend has a row per
// sensor: status, pose, e_pp and std, or why it failed.
Plot PlotNetwork(const Map& map, const NetworkResult& result,
                 const NetworkPlotContext& context, const PlotOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_PLOT_NETWORK_PLOT_H_
