#include "tools/common/cli.h"
