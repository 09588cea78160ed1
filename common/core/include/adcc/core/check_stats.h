// Deprecated path, kept for code written before 0.2: the area adcc/core/ is now adcc/base/
// (adcc::core is the library; docs/architecture.md).
#pragma once
#include "adcc/base/check_stats.h"
