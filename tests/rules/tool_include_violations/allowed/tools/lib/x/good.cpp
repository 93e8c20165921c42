#include "tools/common/cli.h"
#include "tools/lib/y/y.h"
