// Helpers shared by the firmware host tests: the vectors file reader and an independent
// status-reply encoder (written from dc-protocol.md, not from firmware/core).
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fwtest {

struct Vector {
    std::string kind;
    std::vector<uint8_t> bytes;
    std::map<std::string, std::string> fields;  // j= entries are joined with ';'
    std::string description;
    int line = 0;
    int field(const std::string& k) const {
        auto it = fields.find(k);
        if (it == fields.end()) throw std::runtime_error("vector line " + std::to_string(line) + ": no " + k);
        return k == "err" ? std::stoi(it->second, nullptr, 16) : std::stoi(it->second);
    }
};

inline std::vector<Vector> read_vectors(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::vector<Vector> out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        Vector v;
        v.line = n;
        auto hash = line.find(" # ");
        if (hash != std::string::npos) {
            v.description = line.substr(hash + 3);
            line = line.substr(0, hash);
        }
        std::istringstream ss(line);
        ss >> v.kind;
        std::string tok;
        while (ss >> tok) {
            auto eq = tok.find('=');
            if (eq != std::string::npos) {
                auto k = tok.substr(0, eq);
                auto val = tok.substr(eq + 1);
                if (v.fields.count(k)) v.fields[k] += ";" + val; else v.fields[k] = val;
            } else {
                if (tok.size() != 2) throw std::runtime_error("vector line " + std::to_string(n) + ": bad byte " + tok);
                v.bytes.push_back(static_cast<uint8_t>(std::stoi(tok, nullptr, 16)));
            }
        }
        out.push_back(v);
    }
    return out;
}

// FF FF id LEN err [pos_l pos_h] CKS, CKS = ~(id + LEN + err + params) & 0xFF (dc-protocol.md).
inline std::vector<uint8_t> status_bytes(int id, int err, int pos = -1) {
    std::vector<uint8_t> b{0xFF, 0xFF, static_cast<uint8_t>(id), static_cast<uint8_t>(pos < 0 ? 2 : 4),
                           static_cast<uint8_t>(err)};
    if (pos >= 0) {
        b.push_back(static_cast<uint8_t>(pos & 0xFF));
        b.push_back(static_cast<uint8_t>(pos >> 8));
    }
    unsigned sum = 0;
    for (size_t i = 2; i < b.size(); ++i) sum += b[i];
    b.push_back(static_cast<uint8_t>(~sum & 0xFF));
    return b;
}

}  // namespace fwtest
