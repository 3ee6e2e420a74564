// The calibration's figures as the report shows them: which there are, in order, and each one's caption.
#pragma once

#include <string>
#include <vector>

namespace stigmergy {

struct CalibrationFigureCaption {
  std::string stem;     // NAME of NAME.png, NAME.svg, NAME.gp
  std::string caption;  // plain text: how the figure reads, in one sentence, then what it shows (the report escapes it)
};

// The figures write_calibration_figures draws, in the report's order: the targets, the marginals, the pairs, the
// progress.
std::vector<CalibrationFigureCaption> calibration_figure_captions();

}  // namespace stigmergy
