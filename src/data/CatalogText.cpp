#include "data/CatalogText.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include "data/MemoryBudget.h"

namespace nebula {

void CatalogLoadStats::reject(const std::string& where, const std::string& reason)
{
    ++rowsRejected;
    if (rejections.size() < kMaxReportedRejections) rejections.push_back(where + ": " + reason);
}

std::string CatalogLoadStats::summary() const
{
    std::string s =
        std::to_string(rowsRead) + " rows, " + std::to_string(rowsRejected) + " rejected";
    for (const std::string& r : rejections) s += "\n  " + r;
    if (rowsRejected > rejections.size()) {
        s += "\n  ... and " + std::to_string(rowsRejected - rejections.size()) + " more";
    }
    for (const std::string& w : warnings) s += "\n  warning: " + w;
    return s;
}

std::string CatalogLoadStats::rejectionWarning(const std::string& path, std::size_t shown) const
{
    if (rowsRejected == 0) return std::string();
    std::string s = path + ": " + std::to_string(rowsRejected) + " of " + std::to_string(rowsRead) +
                    " rows skipped as bad: ";
    const std::size_t listed = std::min(shown, rejections.size());
    for (std::size_t i = 0; i < listed; ++i) s += (i ? "; " : "") + rejections[i];
    if (rowsRejected > listed)
        s += "; ... (and " + std::to_string(rowsRejected - listed) + " more)";
    return s;
}

namespace {

FileBytes readFile(const std::string& path, std::uint64_t maxBytes, bool headOnly)
{
    FileBytes out;
    struct stat st {};
    // stat first: opening a FIFO for reading would block, and a directory "opens" on Linux.
    if (::stat(path.c_str(), &st) != 0) {
        out.error = path + ": cannot open (" + std::strerror(errno) + ")";
        return out;
    }
    if (S_ISDIR(st.st_mode)) {
        out.error = path + ": is a directory, not a catalogue file";
        return out;
    }
    if (!S_ISREG(st.st_mode)) {
        out.error = path + ": is not a regular file";
        return out;
    }
    std::uint64_t size = std::uint64_t(st.st_size);
    if (headOnly && size > maxBytes) size = maxBytes;
    if (size > maxBytes) {
        out.error = path + ": " + std::to_string(size) + " bytes, over the limit of " +
                    std::to_string(maxBytes) + " bytes for a catalogue";
        return out;
    }
    // The whole file is held at once (and its rows after it): within the memory budget too.
    if (const std::string problem = memoryBudgetProblem(size, path + ": the catalogue file");
        !problem.empty()) {
        out.error = problem;
        return out;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        out.error = path + ": cannot open (" + std::strerror(errno) + ")";
        return out;
    }
    out.bytes.resize(std::size_t(size));
    in.read(out.bytes.data(), std::streamsize(size));
    // A file that shrank between stat and read is reported, not read as zeros.
    if (std::uint64_t(in.gcount()) != size) {
        out.error = path + ": read " + std::to_string(in.gcount()) + " of " + std::to_string(size) +
                    " bytes";
        out.bytes.clear();
        return out;
    }
    out.ok = true;
    return out;
}

}  // namespace

FileBytes readCatalogFile(const std::string& path, std::uint64_t maxBytes)
{
    return readFile(path, maxBytes, false);
}

FileBytes readCatalogFileHead(const std::string& path, std::uint64_t maxBytes)
{
    return readFile(path, maxBytes, true);
}

bool LineCursor::next(std::string_view& line)
{
    if (_pos >= _text.size()) return false;
    const std::size_t end = _text.find('\n', _pos);
    const std::size_t stop = end == std::string_view::npos ? _text.size() : end;
    line = _text.substr(_pos, stop - _pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    _pos = end == std::string_view::npos ? _text.size() : end + 1;
    ++_lineNumber;
    return true;
}

namespace {
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f'; }
}  // namespace

std::string_view trim(std::string_view s)
{
    while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
    return s;
}

std::string lowerAscii(std::string_view s)
{
    std::string out(s);
    for (char& c : out) {
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    }
    return out;
}

std::string identifierKey(std::string_view s)
{
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        if (isSpace(c)) continue;
        out.push_back(c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c);
    }
    return out;
}

bool isBlankOrComment(std::string_view line)
{
    const std::string_view t = trim(line);
    return t.empty() || t.front() == '#';
}

bool splitCsvLine(std::string_view line, std::vector<std::string>& fields, std::string& error)
{
    fields.clear();
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (true) {
        while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::string field;
        if (i < n && line[i] == '"') {
            ++i;
            bool closed = false;
            while (i < n) {
                if (line[i] == '"') {
                    if (i + 1 < n && line[i + 1] == '"') {
                        field.push_back('"');
                        i += 2;
                        continue;
                    }
                    closed = true;
                    ++i;
                    break;
                }
                field.push_back(line[i++]);
            }
            if (!closed) {
                error = "unterminated quote in field " + std::to_string(fields.size() + 1);
                return false;
            }
            while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
            if (i < n && line[i] != ',') {
                error =
                    "text after the closing quote of field " + std::to_string(fields.size() + 1);
                return false;
            }
        } else {
            const std::size_t start = i;
            while (i < n && line[i] != ',') ++i;
            field = std::string(trim(line.substr(start, i - start)));
        }
        fields.push_back(std::move(field));
        if (i >= n) break;
        ++i;  // the comma; a trailing comma yields a last, empty field
        if (i >= n) {
            fields.emplace_back();
            break;
        }
    }
    return true;
}

bool parseFiniteNumber(std::string_view text, double& value)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars refuses a '+'
    if (t.empty()) return false;
    // Only digits, one sign, '.', and an exponent: this keeps "nan" and "inf" out, which
    // from_chars would otherwise accept.
    for (char c : t) {
        if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) {
            return false;
        }
    }
    double v = 0.0;
    const auto result = std::from_chars(t.data(), t.data() + t.size(), v);
    if (result.ec != std::errc() || result.ptr != t.data() + t.size()) return false;
    if (!std::isfinite(v)) return false;
    value = v;
    return true;
}

std::string location(const std::string& path, std::size_t line)
{
    return path + ":" + std::to_string(line);
}

bool mapCsvHeader(const std::vector<std::string>& fields, const char* const* columnNames,
                  int columnCount, int firstOptionalColumn, const char* expectedHeader,
                  int* columnAt, std::string& error)
{
    std::fill(columnAt, columnAt + columnCount, -1);
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name = lowerAscii(trim(fields[i]));
        const auto it = std::find_if(columnNames, columnNames + columnCount,
                                     [&](const char* c) { return name == c; });
        if (it == columnNames + columnCount) {
            error = "unknown column '" + name + "' (expected " + expectedHeader + ")";
            return false;
        }
        const std::size_t column = std::size_t(it - columnNames);
        if (columnAt[column] >= 0) {
            error = "column '" + name + "' appears twice";
            return false;
        }
        columnAt[column] = int(i);
    }
    for (int c = 0; c < columnCount; ++c) {
        const bool optional = firstOptionalColumn >= 0 && c >= firstOptionalColumn;
        if (!optional && columnAt[c] < 0) {
            error = std::string("header lacks column '") + columnNames[c] + "' (expected " +
                    expectedHeader + ")";
            return false;
        }
    }
    return true;
}

std::string readCsvCatalog(const std::string& path, const CsvSchema& schema, int* columnAt,
                           CatalogLoadStats& stats, const CsvRowHandler& row)
{
    const FileBytes file = readCatalogFile(path);
    if (!file.ok) return file.error;
    if (file.bytes.empty()) return path + ": file is empty";
    if (file.bytes.find('\0') != std::string::npos)
        return path + ": contains NUL bytes; not a CSV text file";

    LineCursor lines(file.bytes);
    std::string_view line;
    std::vector<std::string> fields;
    std::string error;
    bool haveHeader = false;
    while (lines.next(line)) {
        if (isBlankOrComment(line)) continue;
        if (line.size() > kMaxCsvLineLength || !splitCsvLine(line, fields, error) ||
            !mapCsvHeader(fields, schema.columnNames, schema.columnCount,
                          schema.firstOptionalColumn, schema.expectedHeader, columnAt, error)) {
            if (error.empty()) error = "header line too long";
            return location(path, lines.lineNumber()) + ": " + error;
        }
        haveHeader = true;
        break;
    }
    if (!haveHeader)
        return path + ": has no header line (expected " + std::string(schema.expectedHeader) + ")";
    const std::size_t columns = fields.size();

    std::string reason;
    while (lines.next(line)) {
        if (isBlankOrComment(line)) continue;
        ++stats.rowsRead;
        const std::string where = location(path, lines.lineNumber());
        if (line.size() > kMaxCsvLineLength) {
            stats.reject(where, "line longer than " + std::to_string(kMaxCsvLineLength) + " bytes");
            continue;
        }
        if (!splitCsvLine(line, fields, error)) {
            stats.reject(where, error);
            continue;
        }
        if (fields.size() != columns) {
            stats.reject(where, "has " + std::to_string(fields.size()) + " fields, the header " +
                                    std::to_string(columns));
            continue;
        }
        reason.clear();
        if (!row(fields, lines.lineNumber(), reason)) stats.reject(where, reason);
    }
    return std::string();
}

}  // namespace nebula
