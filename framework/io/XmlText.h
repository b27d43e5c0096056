#pragma once
// Text for XML and HTML files (VTU, PVD, SVG pictures, report.html): the characters that
// would end a tag or an attribute (& < > ") written as entities.
#include <string>
#include <string_view>

namespace sutura {

std::string xmlEscape(std::string_view text);

}  // namespace sutura
