#include "hal/clock/clock.h"
