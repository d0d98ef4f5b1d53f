#pragma once
// Large image buffers (cv::Mat of 8 MiB and more) in transparent huge pages, for the whole
// process: a print's 65-260 MB images otherwise cost one page fault per 4 KiB. Outputs do not
// change. Called once by map-tools' main and by maptools_bench (huge_pages.cpp says why).
namespace floorcast::maptools {

void use_huge_pages_for_images();

}  // namespace floorcast::maptools
