#pragma once
/// Where lazo finds what it ships beside the program: the plot script and the firmware images.
/// Run from the build tree, they are the source tree's tools/ and the build's AVR images; once
/// installed (`cmake --install build`), <prefix>/share/lazo/{tools,firmware}, found from the
/// program's own path, so an installed lazo works with the build tree gone.
#include <string>

namespace lazo {
namespace paths {

/// The folder that holds lazo_plot.py.
std::string toolsDir();
/// The folder that holds lazo.hex, lazo.elf and the other images.
std::string firmwareDir();
/// The Python interpreter for the plots: $LAZO_PYTHON if set, else the one with matplotlib that
/// CMake found at configure time, else "python3".
std::string pythonInterpreter();

}  // namespace paths
}  // namespace lazo
