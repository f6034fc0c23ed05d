#include "cli/lab_report.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace server {

std::string seed_range(const LabArgs& args) {
    return std::to_string(args.first_seed) + "-" + std::to_string(args.first_seed + args.seeds - 1);
}

std::string fmt(double v, int digits) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
    return buffer;
}

void progress(const std::string& what, int done, int total) {
    std::cerr << "swarmpilot lab: " << what << " " << done << "/" << total << "\n";
}

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
    std::string out = "<table><tr>";
    for (const auto& h : header)
        out += "<th>" + h + "</th>";
    out += "</tr>";
    for (const auto& row : rows) {
        out += "<tr>";
        for (const auto& cell : row)
            out += "<td>" + cell + "</td>";
        out += "</tr>";
    }
    return out + "</table>";
}

void print_table(const std::string& title, const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows) {
    // Each column as wide as its widest cell (16 at least), two spaces apart.
    std::vector<std::size_t> width;
    auto widen = [&](const std::vector<std::string>& row) {
        width.resize(std::max(width.size(), row.size()), 16);
        for (std::size_t c = 0; c < row.size(); ++c)
            width[c] = std::max(width[c], row[c].size());
    };
    widen(header);
    for (const auto& row : rows)
        widen(row);
    auto print_row = [&](const std::vector<std::string>& row) {
        for (std::size_t c = 0; c < row.size(); ++c)
            std::printf("%-*s", static_cast<int>(width[c] + 2), row[c].c_str());
        std::printf("\n");
    };
    std::cout << "\n" << title << "\n";
    print_row(header);
    for (const auto& row : rows)
        print_row(row);
}

}  // namespace server
