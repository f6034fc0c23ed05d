// proto_vectors DIR: writes the golden vectors into DIR (proto/vectors in the repository).
#include <fstream>
#include <iostream>

#include "proto_vectors.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: proto_vectors DIR\n";
        return 2;
    }
    for (const auto& [name, contents] : testing_support::proto_vectors()) {
        std::ofstream out(std::string(argv[1]) + "/" + name, std::ios::binary);
        out << contents;
        if (!out) {
            std::cerr << "proto_vectors: cannot write " << argv[1] << "/" << name << "\n";
            return 1;
        }
    }
    return 0;
}
