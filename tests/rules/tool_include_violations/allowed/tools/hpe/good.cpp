#include "tools/hpe/commands.h"
