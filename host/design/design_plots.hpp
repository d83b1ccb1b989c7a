#pragma once
/// The seed's figures, redrawn from lazo's own numbers (PNG through host/plot). Each is written
/// atomically (a temporary PNG in the same folder, then rename) or not at all.
#include <string>

#include "host/design/pi_design.hpp"
#include "host/plot/plot.hpp"

namespace lazo {
namespace design {

/// Renders to a temporary file next to path and renames it into place.
void renderAtomically(const plot::Figure& figure, const std::string& path);

/// What a figure's title says beside its subject: the plant (and the controller) drawn, and the
/// seed's figure number only when the plant is the seed's.
struct PlotLabels {
  std::string subtitle;  ///< a second title line, e.g. the plant's description
  bool seed = false;     ///< the seed's plant: "(seed Fig. N)" after the title
  /// title + " (seed Fig. N)" when seed, then the subtitle on its own line.
  std::string title(const std::string& title, int seedFigure) const;
};

/// Open-loop step of the plant with its metrics (seed Fig. 4).
void plotOpenLoopStep(const lti::TransferFunction& plant, double tEnd, const std::string& path,
                      const PlotLabels& labels);
/// Bode of a loop with the gain and phase margins marked (seed Fig. 5 and 8); a discrete loop
/// is drawn up to Nyquist. `second` (optional, may be empty) is overlaid, e.g. the discrete loop.
/// `symbol` names the function in the legends: "L" gives L(jw) and L(e^jwT); "P" for the plant
/// alone (its margins are those of the unity-feedback loop around it, as in seed Fig. 5).
void plotBode(const lti::TransferFunction& loop, const std::string& title, const std::string& path,
              const lti::TransferFunction* second = nullptr, const std::string& symbol = "L");
/// Root locus of K (s + a)/s P(s) with the spec region (Re s < -sigma, zeta boundaries) and the
/// chosen closed-loop poles (seed Fig. 6).
void plotRootLocus(const Design& design, const std::string& path, const PlotLabels& labels);
/// Closed-loop step with the 2 % band, settling and overshoot markers, and the control signal
/// (seed Fig. 7 for the continuous loop, Fig. 9 for the discrete one over the continuous one).
void plotClosedLoopStep(const Design& design, Domain domain, const std::string& path,
                        const PlotLabels& labels);

}  // namespace design
}  // namespace lazo
