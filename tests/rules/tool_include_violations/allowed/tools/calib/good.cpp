#include "tools/calib/svs.h"
#include "tools/hpe/commands.h"
#include "tools/lib/x/x.h"
#include "tools/common/cli.h"
