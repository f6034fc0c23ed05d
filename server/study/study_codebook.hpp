#pragma once
// The codebook of a study's export (study_export.hpp): every column of every table, with its
// meaning, unit, range, where it comes from and whether a cell may be empty.
#include <string>

namespace server {

// codebook.csv: file,column,meaning,unit,range,source,required
std::string study_codebook();

}  // namespace server
