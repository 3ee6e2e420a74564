// The sweep's figures as the report shows them: which there are, in order, and each one's caption.
#pragma once

#include <string>
#include <vector>

namespace stigmergy {

enum class SweepFigureSection { kResponses, kInteraction, kMorris, kClaims };

struct SweepFigureCaption {
  std::string stem;  // NAME of NAME.png, NAME.svg, NAME.gp
  SweepFigureSection section;
  // Plain text: how the figure reads in one sentence, then what it averages over (the report escapes it).
  std::string caption;
};

// The figures write_sweep_figures draws for a sweep directory, from the same CSV files, in the report's order:
// the response to each factor in the file's order, the interaction, Morris's screening, the claims map.
std::vector<SweepFigureCaption> sweep_figure_captions(const std::string& dir);

}  // namespace stigmergy
