#include "mixlab/dem/version.h"
namespace mixlab::dem {
int model_version() {
  return 1;
}
}  // namespace mixlab::dem
