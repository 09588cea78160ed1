// The XML side that URDF and SRDF share (scene/urdf_loader.cc): reading a file through the
// load options' FileSource and parsing a document whose root is <robot>, errors naming the file.
#pragma once

#include <tinyxml2.h>

#include <string>

#include "adcc/scene/file_source.h"

namespace adcc::internal {

const tinyxml2::XMLElement* ParseRobotXml(tinyxml2::XMLDocument& doc, const std::string& text,
                                         const std::string& source);
std::string ReadTextFile(const FileSource& files, const std::string& path, const char* what);

}  // namespace adcc::internal
