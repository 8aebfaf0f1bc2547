// A strict RFC 8259 JSON reader for tests: checks that a text is exactly one well-formed JSON
// value and returns the top-level object's members (key -> the member's value as raw text, or
// the decoded text for strings). Enough to test what our tools write; not a general library.
#pragma once

#include <cctype>
#include <map>
#include <stdexcept>
#include <string>

namespace pg::test {

struct JsonMember {
    enum class Kind { String, Number, Boolean, Null, Object, Array } kind;
    std::string text;  // decoded string, or the raw token for the other kinds
};

class JsonChecker {
public:
    // Throws std::runtime_error("offset N: ...") when `text` is not a single JSON object.
    static std::map<std::string, JsonMember> parseObject(const std::string& text) {
        JsonChecker checker(text);
        checker.skipSpace();
        std::map<std::string, JsonMember> members;
        checker.expect('{');
        checker.skipSpace();
        if (checker.peek() != '}') {
            while (true) {
                checker.skipSpace();
                std::string key = checker.parseString();
                checker.skipSpace();
                checker.expect(':');
                checker.skipSpace();
                if (members.count(key)) checker.fail("duplicate key '" + key + "'");
                members[key] = checker.parseValue();
                checker.skipSpace();
                if (checker.peek() == ',') {
                    ++checker.position_;
                    continue;
                }
                break;
            }
        }
        checker.expect('}');
        checker.skipSpace();
        if (checker.position_ != text.size()) checker.fail("trailing characters");
        return members;
    }

private:
    explicit JsonChecker(const std::string& text) : text_(text) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("offset " + std::to_string(position_) + ": " + what);
    }
    char peek() const { return position_ < text_.size() ? text_[position_] : '\0'; }
    void expect(char c) {
        if (peek() != c) fail(std::string("expected '") + c + "'");
        ++position_;
    }
    void skipSpace() {
        while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\n' ||
                                            text_[position_] == '\r' || text_[position_] == '\t')) {
            ++position_;
        }
    }
    void expectWord(const char* word) {
        for (const char* c = word; *c; ++c) expect(*c);
    }

    std::string parseString() {
        expect('"');
        std::string out;
        while (true) {
            if (position_ >= text_.size()) fail("unterminated string");
            char c = text_[position_++];
            if (c == '"') return out;
            if (static_cast<unsigned char>(c) < 0x20) fail("control character in string");
            if (c != '\\') {
                out += c;
                continue;
            }
            char escape = peek();
            ++position_;
            switch (escape) {
                case '"':
                    out += '"';
                    break;
                case '\\':
                    out += '\\';
                    break;
                case '/':
                    out += '/';
                    break;
                case 'b':
                    out += '\b';
                    break;
                case 'f':
                    out += '\f';
                    break;
                case 'n':
                    out += '\n';
                    break;
                case 'r':
                    out += '\r';
                    break;
                case 't':
                    out += '\t';
                    break;
                case 'u': {
                    unsigned code = 0;
                    for (int i = 0; i < 4; ++i) {
                        char h = peek();
                        if (!std::isxdigit(static_cast<unsigned char>(h))) fail("bad \\u escape");
                        code = code * 16 + unsigned(std::isdigit(static_cast<unsigned char>(h))
                                                        ? h - '0'
                                                        : std::tolower(h) - 'a' + 10);
                        ++position_;
                    }
                    if (code >= 0x80) fail("non-ASCII \\u escapes are not used by our writers");
                    out += char(code);
                    break;
                }
                default:
                    fail("bad escape");
            }
        }
    }

    std::string parseNumber() {
        size_t start = position_;
        if (peek() == '-') ++position_;
        if (peek() == '0') {
            ++position_;
        } else if (std::isdigit(static_cast<unsigned char>(peek()))) {
            while (std::isdigit(static_cast<unsigned char>(peek()))) ++position_;
        } else {
            fail("bad number");
        }
        if (peek() == '.') {
            ++position_;
            if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("bad fraction");
            while (std::isdigit(static_cast<unsigned char>(peek()))) ++position_;
        }
        if (peek() == 'e' || peek() == 'E') {
            ++position_;
            if (peek() == '+' || peek() == '-') ++position_;
            if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("bad exponent");
            while (std::isdigit(static_cast<unsigned char>(peek()))) ++position_;
        }
        return text_.substr(start, position_ - start);
    }

    // Skips a nested object or array, checking its syntax; returns its raw text.
    std::string parseContainer(char open, char close) {
        size_t start = position_;
        expect(open);
        skipSpace();
        if (peek() == close) {
            ++position_;
            return text_.substr(start, position_ - start);
        }
        while (true) {
            skipSpace();
            if (open == '{') {
                parseString();
                skipSpace();
                expect(':');
                skipSpace();
            }
            parseValue();
            skipSpace();
            if (peek() == ',') {
                ++position_;
                continue;
            }
            expect(close);
            return text_.substr(start, position_ - start);
        }
    }

    JsonMember parseValue() {
        char c = peek();
        if (c == '"') return {JsonMember::Kind::String, parseString()};
        if (c == '{') return {JsonMember::Kind::Object, parseContainer('{', '}')};
        if (c == '[') return {JsonMember::Kind::Array, parseContainer('[', ']')};
        if (c == 't') {
            expectWord("true");
            return {JsonMember::Kind::Boolean, "true"};
        }
        if (c == 'f') {
            expectWord("false");
            return {JsonMember::Kind::Boolean, "false"};
        }
        if (c == 'n') {
            expectWord("null");
            return {JsonMember::Kind::Null, "null"};
        }
        return {JsonMember::Kind::Number, parseNumber()};
    }

    const std::string& text_;
    size_t position_ = 0;
};

}  // namespace pg::test
