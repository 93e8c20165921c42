#include "tools/lib/x/x.h"
