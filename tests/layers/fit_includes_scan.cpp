// The control for fit_includes_store.cpp: fit/ may use scan/, which comes before it, so this
// builds with the same view of the headers.
#include "scan/markers.h"
