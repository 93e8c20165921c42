#include "tools/lib/cascade/haar_cascade.h"
#include "tools/detect/x.h"
