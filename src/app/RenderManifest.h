#pragma once
// What made the frames of a sequence in an output folder: DIR/.STEM.render, a few key = value
// lines (the scene file's fingerprint, the image size, the ray steps, the clock override).
// `nebula render --resume` skips the frames already there only when this render would make the
// same pixels; frames of an edited scene or another size are refused with what differs,
// instead of being mixed into one film. Files the scene names (nebula data, catalogues) are not
// fingerprinted: their paths are in the scene text, their contents are taken as unchanged.

#include <map>
#include <string>

namespace nebula {

class RenderManifest {
public:
    void set(const std::string& key, const std::string& value) { _fields[key] = value; }
    // "" when `other` (the folder's) describes the same render; otherwise the fields that
    // differ, "size: 64x64 there, 128x128 now; ...".
    std::string differencesFrom(const RenderManifest& other) const;

    // DIR/.STEM.render
    static std::string pathFor(const std::string& dir, const std::string& stem);
    // false when there is none; throws InputError when it is not a manifest of ours.
    bool read(const std::string& path);
    void write(
        const std::string& path) const;  // atomically (writeAtomically, data/TemporaryFiles.h)

private:
    std::map<std::string, std::string> _fields;
};

}  // namespace nebula
