#pragma once
// Forwards to test_support.h, which now holds the shared test helpers, for branches that
// still include this name. Include test_support.h in new code.

#include "test_support.h"
