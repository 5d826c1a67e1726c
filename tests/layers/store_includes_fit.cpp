// Compiled as part of store/ would be (with store's view of the headers), this must not build:
// store/ depends on no algorithm module, and fit/ comes after it in the layer order. The tests
// "layers: ..." in CMakeLists.txt.
#include "fit/registration.h"
