#include "csv_table.hpp"

#include <fstream>
#include <sstream>

namespace testing_support {

std::vector<CsvRow> read_csv(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string h; std::getline(hs, h, ',');)
        header.push_back(h);
    std::vector<CsvRow> rows;
    while (std::getline(in, line)) {
        std::stringstream ls(line);
        CsvRow row;
        std::string cell;
        for (std::size_t k = 0; k < header.size() && std::getline(ls, cell, ','); ++k)
            row[header[k]] = cell;
        rows.push_back(row);
    }
    return rows;
}

}  // namespace testing_support
