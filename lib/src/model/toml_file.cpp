#include "arm/model/toml_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "model/toml_reader.hpp"

namespace arm {

namespace {

// The short escapes of a TOML basic string (toml.io, v1.0.0 "String"); 0 when a character has
// none.
char short_escape(char c) {
    switch (c) {
        case '\b': return 'b';
        case '\t': return 't';
        case '\n': return 'n';
        case '\f': return 'f';
        case '\r': return 'r';
        case '"': return '"';
        case '\\': return '\\';
        default: return 0;
    }
}

bool is_control(unsigned char c) { return c < 0x20 || c == 0x7f; }

}  // namespace

std::string toml_basic_string(std::string_view text) {
    std::string out = "\"";
    for (char c : text) {
        if (char e = short_escape(c)) {
            out += '\\';
            out += e;
        } else if (is_control(static_cast<unsigned char>(c))) {
            out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
        } else {
            out += c;  // UTF-8 bytes of other characters pass as they are
        }
    }
    return out + "\"";
}

toml::table parse_toml_text(std::string_view text, const std::string& origin) {
    try {
        return toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        const int line = static_cast<int>(e.source().begin.line);
        throw TomlError(origin, line, "",
                        fmt::format("{}:{}: not valid TOML: {}", origin, line, e.description()));
    }
}

bool read_text_file(const std::string& path, std::string& text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream content;
    content << in.rdbuf();
    text = content.str();
    return true;
}

void TomlReader::fail(const toml::node* node, const std::string& field,
                      const std::string& what) const {
    const int line = node ? static_cast<int>(node->source().begin.line) : 0;
    const std::string where = line > 0 ? fmt::format("{}:{}", origin_, line) : origin_;
    throw TomlError(origin_, line, field, fmt::format("{}: {}: {}", where, field, what));
}

const toml::node* TomlReader::need(const toml::table& t, std::string_view key,
                                   const std::string& field, const toml::node* parent) const {
    const toml::node* n = t.get(key);
    if (!n) fail(parent, field, "missing");
    return n;
}

double TomlReader::number(const toml::node* n, const std::string& field,
                          const NumberRange& range) const {
    if (auto v = n->value<double>()) {
        if (auto e = range_error("", *v, range)) fail(n, field, *e);
        return *v;
    }
    fail(n, field, "must be a number in " + range.str());
}

int TomlReader::integer(const toml::node* n, const std::string& field,
                        const NumberRange& range) const {
    if (auto v = n->as_integer()) {
        // Compared as a double: the ranges are within ±2^31, where every integer is exact, and a
        // larger one is outside whatever it rounds to.
        const double x = static_cast<double>(v->get());
        if (auto e = range_error("", x, range)) fail(n, field, *e);
        return static_cast<int>(v->get());
    }
    fail(n, field, "must be an integer in " + range.str());
}

std::string TomlReader::string(const toml::node* n, const std::string& field) const {
    if (auto v = n->value<std::string>()) return *v;
    fail(n, field, "must be a string");
}

const toml::table& TomlReader::table(const toml::node* n, const std::string& field) const {
    if (auto t = n->as_table()) return *t;
    fail(n, field, "must be a table");
}

std::pair<double, double> TomlReader::range(const toml::node* n, const std::string& field,
                                            const NumberRange& range) const {
    auto a = n->as_array();
    if (!a || a->size() != 2) fail(n, field, "must be a list of two numbers [min, max]");
    return {number(a->get(0), field + "[0]", range), number(a->get(1), field + "[1]", range)};
}

Eigen::Vector3d TomlReader::vec3(const toml::node* n, const std::string& field,
                                 const NumberRange& range) const {
    auto a = n->as_array();
    if (!a || a->size() != 3) fail(n, field, "must be a list of three numbers [x, y, z]");
    return {number(a->get(0), field + "[0]", range), number(a->get(1), field + "[1]", range),
            number(a->get(2), field + "[2]", range)};
}

void TomlReader::only_keys(const toml::table& t, std::initializer_list<std::string_view> keys,
                           const std::string& path) const {
    for (auto&& [k, v] : t) {
        bool known = false;
        for (auto key : keys) known = known || k.str() == key;
        if (!known)
            fail(&v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()),
                 "unknown field");
    }
}

}  // namespace arm
