#include "floorcast/maptools/huge_pages.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/core/mat.hpp>

namespace floorcast::maptools {
namespace {

// cv::Mat buffers of 8 MiB and more in anonymous mappings advised as transparent huge pages
// (madvise(2), MADV_HUGEPAGE; the kernel's "madvise" THP mode, Debian's default). A print's
// images are 65-260 MB each and every one is written once soon after it is allocated: with 4 KiB
// pages that is one page fault per 4 KiB (16 000 per 65 MB image), which on this machine's VM
// cost more than the image work itself (perf: 25-35 % of BM_PlanToGrid in the kernel's fault
// path); a 2 MiB page takes 512 times fewer. Smaller buffers go to cv::fastMalloc as before.
// The layout of a Mat is unchanged (same steps, same contents): only where its bytes live.
constexpr std::size_t kHuge = std::size_t{2} << 20;
constexpr std::size_t kMinSize = std::size_t{8} << 20;

std::size_t mapping_bytes(std::size_t total) { return (total + kHuge - 1) / kHuge * kHuge + kHuge; }

class HugePageAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step,
                         cv::AccessFlag, cv::UMatUsageFlags) const override {
    // The element layout as OpenCV's own StdMatAllocator computes it (modules/core/src/matrix.cpp).
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; i--) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP) {
          CV_Assert(total <= step[i]);
          total = step[i];
        } else {
          step[i] = total;
        }
      }
      total *= size_t(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = total;
    if (data0) {
      u->data = u->origdata = static_cast<uchar*>(data0);
      u->flags |= cv::UMatData::USER_ALLOCATED;
    } else if (total >= kMinSize) {
      const std::size_t bytes = mapping_bytes(total);
      void* base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (base == MAP_FAILED) {
        delete u;
        CV_Error(cv::Error::StsNoMem, "mmap of an image buffer failed");
      }
      // Huge pages need 2 MiB alignment: the data starts at the first boundary in the mapping.
      const auto a = (reinterpret_cast<std::uintptr_t>(base) + kHuge - 1) / kHuge * kHuge;
      madvise(reinterpret_cast<void*>(a), bytes - (a - reinterpret_cast<std::uintptr_t>(base)),
              MADV_HUGEPAGE);  // advice only: without THP the mapping works with small pages
      u->origdata = static_cast<uchar*>(base);
      u->data = reinterpret_cast<uchar*>(a);
      u->userdata = base;  // marks a mapping
    } else {
      u->data = u->origdata = static_cast<uchar*>(cv::fastMalloc(total));
    }
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
    return u != nullptr;
  }
  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    CV_Assert(u->urefcount == 0);
    CV_Assert(u->refcount == 0);
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) {
      if (u->userdata)
        munmap(u->userdata, mapping_bytes(u->size));
      else
        cv::fastFree(u->origdata);
      u->origdata = nullptr;
    }
    delete u;
  }
};

}  // namespace

void use_huge_pages_for_images() {
  static HugePageAllocator allocator;  // lives as long as any Mat it made
  cv::Mat::setDefaultAllocator(&allocator);
}

}  // namespace floorcast::maptools
