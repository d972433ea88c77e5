// Whole-process OBJ load with rapidobj (https://github.com/guybrush77/rapidobj), for
// benches/obj_load.rs: parse and triangulate, as rapidobj's users do (no vertex
// deduplication). Prints "<ms> <peak RSS KiB> <positions> <triangles>".
//
//   g++ -O3 -std=c++17 -pthread -I<rapidobj>/include rapidobj_load.cpp -o rapidobj_load
#include "rapidobj/rapidobj.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

static long peak_rss_kb() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
    }
    return 0;
}

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE.obj\n", argv[0]);
        return 2;
    }
    auto t0 = std::chrono::steady_clock::now();
    rapidobj::Result r = rapidobj::ParseFile(argv[1]);
    if (r.error) {
        std::fprintf(stderr, "error: %s\n", r.error.code.message().c_str());
        return 1;
    }
    if (!rapidobj::Triangulate(r)) {
        std::fprintf(stderr, "error: %s\n", r.error.code.message().c_str());
        return 1;
    }
    size_t tris = 0;
    for (const auto& s : r.shapes) tris += s.mesh.indices.size() / 3;
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%f %ld %zu %zu\n", ms, peak_rss_kb(), r.attributes.positions.size() / 3, tris);
    return 0;
}
