#include "tools/calib/remap.h"
#include "tools/common/cli.h"
