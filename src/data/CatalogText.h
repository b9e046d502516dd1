#pragma once
// Shared plumbing of the catalogue readers (stars, nebulae): bounded file reading, line
// iteration, CSV fields, numbers, and the load statistics every reader reports.
//
// Catalogues come from users and from the network, so nothing here trusts its input: files are
// capped at kMaxCatalogFileBytes before anything is allocated, lines are iterated over the one
// buffer without copying, and numbers must be finite decimals.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace nebula {

// Larger files are refused before reading. The largest real input, KStars' stars.dat, is 7.4 MiB;
// 2 GiB leaves room for big user catalogues and keeps 32-bit offsets in binary files meaningful.
constexpr std::uint64_t kMaxCatalogFileBytes = std::uint64_t(2) << 30;

// How many rejected rows a load report spells out; the rest are only counted.
constexpr std::size_t kMaxReportedRejections = 10;

struct CatalogLoadStats {
    std::size_t rowsRead = 0;             // data rows seen: not comments, blank lines or headers
    std::size_t rowsRejected = 0;         // of those, rows skipped as bad
    std::vector<std::string> rejections;  // the first kMaxReportedRejections: "file:line: why"
    std::vector<std::string> warnings;    // file-level oddities that did not stop the load

    std::size_t rowsAccepted() const { return rowsRead - rowsRejected; }
    void reject(const std::string& where, const std::string& reason);
    // One line for logs: "125982 rows, 0 rejected" plus the first reasons, if any.
    std::string summary() const;
    // For the user, when rows were skipped: "PATH: 3 of 120 rows skipped as bad: PATH:12: why;
    // PATH:15: why; ... (and 1 more)", the first `shown` reasons. Empty when none were.
    std::string rejectionWarning(const std::string& path, std::size_t shown = 3) const;
};

struct FileBytes {
    bool ok = false;
    std::string error;  // names the file: "catalogs/x.csv: cannot open (No such file...)"
    std::string bytes;
};

// Reads a whole regular file of at most maxBytes. Refuses directories, devices and FIFOs (which
// could block or never end) and files over the limit, each with a message naming the path.
FileBytes readCatalogFile(const std::string& path, std::uint64_t maxBytes = kMaxCatalogFileBytes);

// The first at most maxBytes of a file, with the same checks (for recognising its format).
FileBytes readCatalogFileHead(const std::string& path, std::uint64_t maxBytes);

// Iterates over the lines of a buffer; strips "\n" and "\r\n"; numbers lines from 1.
class LineCursor {
public:
    explicit LineCursor(std::string_view text) : _text(text) {}
    bool next(std::string_view& line);
    std::size_t lineNumber() const { return _lineNumber; }

private:
    std::string_view _text;
    std::size_t _pos = 0;
    std::size_t _lineNumber = 0;
};

std::string_view trim(std::string_view s);
std::string lowerAscii(std::string_view s);
// Lower-cased with all whitespace removed: "NGC 1976" and "ngc1976" are the same key.
std::string identifierKey(std::string_view s);
bool isBlankOrComment(std::string_view line);  // empty, whitespace, or first non-space is '#'

// Splits one CSV line (RFC 4180 quoting: "a, b" and "say ""hi"""), trimming unquoted fields.
// False with a reason for an unterminated quote or text after a closing quote.
bool splitCsvLine(std::string_view line, std::vector<std::string>& fields, std::string& error);

// A finite decimal number ("-1.44", "+3", "1e3"), whitespace around it allowed. Rejects empty
// text, "nan", "inf" and trailing junk. Locale-independent.
bool parseFiniteNumber(std::string_view text, double& value);

// Maps a CSV header's names to column positions: columnAt[c] is the field index of
// columnNames[c], or -1 if absent. Unknown and repeated names are errors, and so is a missing
// column before firstOptionalColumn (the columns from it on may be left out; -1: none may);
// expectedHeader is quoted in messages.
bool mapCsvHeader(const std::vector<std::string>& fields, const char* const* columnNames,
                  int columnCount, int firstOptionalColumn, const char* expectedHeader,
                  int* columnAt, std::string& error);

// Longest CSV line a catalogue reader accepts; longer rows are rejected (the header: fatal).
constexpr std::size_t kMaxCsvLineLength = 64 * 1024;

struct CsvSchema {
    const char* const* columnNames;
    int columnCount;
    int firstOptionalColumn;  // this column and those after it may be absent; -1: none may
    const char* expectedHeader;
};

// Called for each well-formed data row (as many fields as the header); false rejects the row
// with `reason`.
using CsvRowHandler = std::function<bool(const std::vector<std::string>& fields,
                                         std::size_t lineNumber, std::string& reason)>;

// The shared body of the CSV catalogue readers: reads the file (bounded), refuses empty or
// binary (NUL) files, maps the header into columnAt (see mapCsvHeader), then walks the data
// rows, skipping blanks and comments, counting every row in stats and rejecting over-long
// lines, bad quoting and wrong field counts before `row` sees them. Returns a message naming
// the file (and line) when the file as a whole is unusable; empty otherwise.
std::string readCsvCatalog(const std::string& path, const CsvSchema& schema, int* columnAt,
                           CatalogLoadStats& stats, const CsvRowHandler& row);

// "path:line" for messages.
std::string location(const std::string& path, std::size_t line);

}  // namespace nebula
