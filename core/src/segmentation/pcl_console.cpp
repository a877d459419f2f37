#include "segmentation/pcl_console.h"

#include <pcl/console/print.h>

namespace primgrasp::internal {

void quiet_pcl_console() {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
}

}  // namespace primgrasp::internal
