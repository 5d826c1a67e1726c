// Compiled as part of fit/ would be (with fit's view of the headers), this must not build:
// store/ comes after fit/ in the layer order. tests "layers: ..." in CMakeLists.txt.
#include "store/models.h"
