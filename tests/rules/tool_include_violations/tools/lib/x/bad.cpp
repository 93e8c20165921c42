#include "tools/run/y.h"
#include "tools/common/cli.h"
