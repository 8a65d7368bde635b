// The reader of the shared DC-protocol vector file, tests/vectors/dc-protocol.txt (its header
// comment defines the line format: `KIND hex bytes... key=value... # description`). Used by the
// library's codec tests and the firmware's host tests, so both read the file the same way.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dcvectors {

struct Vector {
    int line = 0;  //!< line number in the file, for messages
    std::string kind;
    std::vector<std::uint8_t> bytes;
    std::multimap<std::string, std::string> fields;  //!< `j=` may repeat, in order
    std::string description;

    bool has(const std::string& key) const { return fields.count(key) != 0; }
    //! The first value of `key` as an integer (`err` is hexadecimal); throws when absent.
    int field(const std::string& key) const {
        const auto it = fields.find(key);
        if (it == fields.end())
            throw std::runtime_error("dc-protocol.txt line " + std::to_string(line) + ": no " + key + "=");
        return std::stoi(it->second, nullptr, key == "err" ? 16 : 10);
    }
    //! Every value of `key`, in file order.
    std::vector<std::string> all(const std::string& key) const {
        std::vector<std::string> out;
        const auto [b, e] = fields.equal_range(key);
        for (auto it = b; it != e; ++it) out.push_back(it->second);
        return out;
    }
};

//! Every vector of the file; throws std::runtime_error naming the line on a malformed one.
inline std::vector<Vector> read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::vector<Vector> out;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty() || line[0] == '#') continue;
        auto fail = [&](const std::string& what) {
            throw std::runtime_error(path + ": line " + std::to_string(n) + ": " + what);
        };
        Vector v;
        v.line = n;
        if (const auto hash = line.find(" # "); hash != std::string::npos) {
            v.description = line.substr(hash + 3);
            line.resize(hash);
        }
        std::istringstream ss(line);
        ss >> v.kind;
        for (std::string tok; ss >> tok;) {
            if (const auto eq = tok.find('='); eq != std::string::npos) {
                v.fields.emplace(tok.substr(0, eq), tok.substr(eq + 1));
            } else if (!v.fields.empty()) {
                fail("hex byte " + tok + " after a field");
            } else if (tok.size() != 2 || tok.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
                fail("bad byte " + tok + " (two hex digits expected)");
            } else {
                v.bytes.push_back(static_cast<std::uint8_t>(std::stoi(tok, nullptr, 16)));
            }
        }
        out.push_back(std::move(v));
    }
    return out;
}

}  // namespace dcvectors
