// The control for store_includes_fit.cpp: store/ may use body/, which comes before it, so this
// builds with the same view of the headers.
#include "body/rig.h"
