// Invalid scene files: each must come back as errors with the right place and a message that
// says what was expected and what was found, never as a crash. One fixture per kind of mistake
// in tests/data/scenes/bad/; every fixture there must have a row in the table below.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "SceneTestUtil.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

using test::allErrors;
using test::sceneFixture;

struct BadCase {
    const char* file;      // in tests/data/scenes/bad/
    int line;              // of the first error; 0 for file-level problems
    const char* keyPath;   // of the first error
    const char* fragment;  // in the first error's message
};

// The first error (in file order) of each fixture.
const BadCase kBadCases[] = {
    {"empty.toml", 0, "", "empty scene file: expected at least a [camera] table"},
    {"comments_only.toml", 0, "", "empty scene file: expected at least a [camera] table"},
    {"syntax_error.toml", 3, "", "invalid TOML: "},
    {"truncated.toml", 6, "", "invalid TOML: "},
    {"binary_garbage.toml", 3, "", "invalid TOML: "},
    {"invalid_utf8.toml", 4, "", "invalid TOML: Encountered invalid utf-8 sequence"},
    {"deep_arrays.toml", 2, "", "exceeded maximum nested value depth"},
    {"unknown_key.toml", 5, "nebula[0].sizepc",
     "unknown key 'sizepc' in [[nebula]]; did you mean 'size_pc'?"},
    {"unknown_table.toml", 1, "rendr",
     "unknown table [rendr] at top level; did you mean [render]?"},
    {"key_outside_table.toml", 1, "steps",
     "unknown key 'steps' at top level; it belongs in [render]"},
    {"wrong_type.toml", 2, "render.width",
     "expected an integer from 16 to 16384, got a string (\"512\")"},
    {"float_for_int.toml", 2, "render.width", "expected an integer from 16 to 16384, got 128.5"},
    {"steps_zero.toml", 2, "render.steps", "expected an integer from 1 to 4096, got 0"},
    {"steps_huge.toml", 4, "render.steps", "expected an integer from 1 to 4096, got 1000000000"},
    {"width_too_large.toml", 2, "render.width", "expected an integer from 16 to 16384, got 20000"},
    {"negative_size.toml", 11, "nebula[2].size_pc", "expected a number > 0 and <= 100000, got -3"},
    {"nan_exposure.toml", 2, "render.exposure", "expected a number from -20 to 20, got nan"},
    {"inf_component.toml", 2, "camera.position[1]", "expected a finite number, got -inf"},
    {"negative_colour.toml", 2, "render.background[1]", "expected a number >= 0, got -0.1"},
    {"vec3_wrong_length.toml", 2, "camera.position",
     "expected an array of 3 numbers, got an array of 2 values"},
    {"zero_up.toml", 2, "camera.up", "expected an array of 3 numbers, not all zero, got [0.0"},
    {"fisheye_fov_out_of_range.toml", 10, "camera.fisheye_fov_deg",
     "expected a number from 180 to 230, got 250.0"},
    {"stereo_fisheye.toml", 11, "camera.stereo",
     "expected projection = \"perspective\" or \"equirectangular\" with stereo = \"top_bottom\", "
     "got \"fisheye\""},
    {"ortho_without_height.toml", 3, "camera.projection",
     "expected ortho_height_pc (the view's height in pc) with projection = \"orthographic\", got "
     "none"},
    {"ortho_height_with_perspective.toml", 3, "camera.ortho_height_pc",
     "expected projection = \"orthographic\" with ortho_height_pc, got a perspective camera"},
    {"fov_too_narrow.toml", 3, "camera.fov_deg", "expected a number from 0.01 to 179, got 0.005"},
    {"bad_choice.toml", 2, "render.tone_map",
     "expected one of \"linear\", \"reinhard\", \"aces\", got \"acse\"; did you mean \"aces\"?"},
    {"duplicate_names.toml", 10, "nebula[2].name",
     "expected a name not used by another nebula, got \"orion\" (already the name of nebula[0] "
     "at line 4)"},
    {"look_at_equals_position.toml", 3, "camera.look_at",
     "expected look_at to differ from position, got both [1.0, 2.0, 3.0]"},
    {"up_parallel.toml", 4, "camera.up", "expected up not parallel to the view direction"},
    {"resolution_not_power_of_two.toml", 6, "nebula[0].generator.resolution",
     "expected a power of two from 16 to 512, got 100"},
    {"cavity_outside_shell.toml", 8, "nebula[0].generator.cavity_radius",
     "expected cavity_radius < shell_radius, got 0.3 >= 0.2"},
    {"format_2.toml", 1, "format", "expected 1 (this build reads scene format 1), got 2"},
    {"missing_camera.toml", 0, "", "missing required table [camera]"},
    {"missing_name.toml", 3, "nebula[0]", "missing required key 'name' in [[nebula]]"},
    {"nebula_not_array.toml", 3, "nebula",
     "expected an array of tables [[nebula]], got a table (write [[nebula]] for each one"},
    {"multiple_errors.toml", 3, "render.width", "expected an integer from 16 to 16384, got 8"},
    {"stars_mag_limit.toml", 4, "stars.mag_limit", "expected a number from -30 to 30, got 40"},
    {"stars_catalog_missing.toml", 4, "stars.catalog",
     "expected an existing star catalogue file (or a folder of Stellarium catalogues), got "
     "\"no-such-catalogue.dat\" (looked for "},
    {"star_missing_position.toml", 3, "star[0]", "missing required key 'position' in [[star]]"},
    {"star_bv_out_of_range.toml", 6, "star[0].bv", "expected a number from -0.4 to 2, got 3.5"},
    {"catalog_unknown_id.toml", 4, "nebula[0].catalog",
     "expected an id of the nebula catalogue, got \"M422\"; did you mean \"M42\"?"},
    {"catalog_and_position.toml", 6, "nebula[0].catalog",
     "expected only one way of placing it, got both 'position' (line 5) and 'catalog'"},
    {"ra_bad_string.toml", 5, "nebula[0].ra",
     "got \"05h75m00s\" (right ascension \"05h75m00s\": minutes must be below 60"},
    {"ra_missing_distance.toml", 3, "nebula[0]",
     "missing key 'distance_pc' (a position on the sky needs a distance"},
    {"catalog_file_missing.toml", 4, "catalogs.nebulae",
     "expected an existing nebula catalogue file, got \"no-such-nebulae.csv\" (looked for "},
    {"camera_look_at_twice.toml", 3, "camera.look_at_catalog",
     "expected only one of 'look_at' and 'look_at_catalog', got both"},
    {"stars_not_array.toml", 3, "star",
     "expected an array of tables [[star]], got a table (write [[star]] for each one"},
};

// Names the case in gtest's output instead of dumping the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

class SceneLoaderBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneLoaderBad, ReportsFirstErrorWithPlaceAndMessage)
{
    const BadCase& c = GetParam();
    const std::string path = sceneFixture(std::string("bad/") + c.file);
    const SceneLoadResult result = loadSceneFile(path);
    ASSERT_FALSE(result.ok()) << c.file << " loaded without errors";
    const SceneError& e = result.errors.front();
    EXPECT_EQ(e.file, path);
    EXPECT_EQ(e.line, c.line) << allErrors(result);
    EXPECT_EQ(e.keyPath, c.keyPath) << allErrors(result);
    EXPECT_NE(e.message.find(c.fragment), std::string::npos)
        << "expected fragment: " << c.fragment << "\n"
        << allErrors(result);
    if (c.line > 0) {
        EXPECT_GT(e.column, 0) << allErrors(result);
    }
}

std::string caseName(const ::testing::TestParamInfo<BadCase>& info)
{
    std::string name = info.param.file;
    name = name.substr(0, name.find('.'));
    std::replace_if(
        name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
    return name;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, SceneLoaderBad, ::testing::ValuesIn(kBadCases), caseName);

TEST(SceneLoaderBadFixtures, EveryFixtureHasAnExpectation)
{
    std::set<std::string> covered;
    for (const BadCase& c : kBadCases) covered.insert(c.file);
    for (const auto& entry : std::filesystem::directory_iterator(sceneFixture("bad")))
        EXPECT_TRUE(covered.count(entry.path().filename().string()))
            << entry.path() << " has no row in kBadCases";
}

TEST(SceneLoaderBadDetails, ErrorFormatNamesFileLineColumnAndKey)
{
    const std::string path = sceneFixture("bad/negative_size.toml");
    const SceneLoadResult result = loadSceneFile(path);
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].format(),
              path + ":11:11: nebula[2].size_pc: expected a number > 0 and <= 100000, got -3");
}

TEST(SceneLoaderBadDetails, FileLevelErrorFormatHasNoLine)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("bad/missing_camera.toml"));
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].format(),
              sceneFixture("bad/missing_camera.toml") + ": missing required table [camera]");
}

TEST(SceneLoaderBadDetails, AllErrorsComeBackInFileOrder)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("bad/multiple_errors.toml"));
    // toml++ keeps keys sorted by name (colour < fov_deg < size_pc < steps < width); the loader
    // must undo that.
    std::vector<std::pair<int, std::string>> got;
    for (const SceneError& e : result.errors) got.emplace_back(e.line, e.keyPath);
    const std::vector<std::pair<int, std::string>> expected = {
        {3, "render.width"},       {4, "render.steps"},      {7, "camera.fov_deg"},
        {11, "nebula[0].size_pc"}, {12, "nebula[0].colour"},
    };
    EXPECT_EQ(got, expected) << allErrors(result);
    EXPECT_NE(result.errors.back().message.find("unknown key 'colour' in [[nebula]]"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, IntegralFloatForIntegerSaysHowToWriteIt)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("bad/float_for_int.toml"));
    ASSERT_EQ(result.errors.size(), 2u) << allErrors(result);
    EXPECT_EQ(result.errors[1].line, 3);
    EXPECT_EQ(result.errors[1].keyPath, "render.height");
    EXPECT_NE(result.errors[1].message.find("got 128.0 (write an integer without a decimal point)"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, MissingFile)
{
    const std::string path = sceneFixture("bad/does-not-exist.toml");
    const SceneLoadResult result = loadSceneFile(path);
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].line, 0);
    EXPECT_EQ(result.errors[0].format(),
              path + ": cannot open scene file: No such file or directory");
}

TEST(SceneLoaderBadDetails, DirectoryIsNotAScene)
{
    const SceneLoadResult result = loadSceneFile(sceneFixture("bad"));
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].line, 0);
    EXPECT_NE(result.errors[0].message.find("cannot open scene file: Is a directory"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, HugeFileIsRefusedBeforeParsing)
{
    const std::string path = std::string(NEBULA_TEST_OUTPUT_DIR) + "/huge-scene.toml";
    {
        // Valid TOML all the way: only its size is wrong.
        std::FILE* f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        const std::string line = "# padding padding padding padding padding padding padding\n";
        std::fputs("[camera]\n", f);
        for (size_t written = 0; written <= (17u << 20); written += line.size())
            std::fputs(line.c_str(), f);
        std::fclose(f);
    }
    const SceneLoadResult result = loadSceneFile(path);
    std::filesystem::remove(path);
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].line, 0);
    EXPECT_NE(result.errors[0].message.find("scene file is too large"), std::string::npos)
        << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("the limit is 16 MiB"), std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, EndlessInputIsCutOff)
{
    // /dev/zero has no size to check up front: a device is refused before it is opened
    // (data/InputFile.h; a FIFO would block the open), and the capped read stays behind that.
    if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
    const SceneLoadResult result = loadSceneFile("/dev/zero");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find(
                  "cannot open scene file: is a character device, not a regular file"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, DeeplyDottedHeaderIsRefusedNotCrashed)
{
    // 50,000 parts overflow toml++'s recursion; the guard must refuse it before parsing.
    std::string header = "[camera]\n[a";
    for (int i = 0; i < 50000; ++i) header += ".a";
    header += "]\n";
    const SceneLoadResult result = loadSceneString(header, "deep.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].line, 2);
    EXPECT_NE(result.errors[0].message.find("nested too deeply"), std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, DeeplyDottedKeyIsRefusedNotCrashed)
{
    std::string text = "[camera]\n\"q\"";
    for (int i = 0; i < 50000; ++i) text += ".\"q\"";
    text += " = 1\n";
    const SceneLoadResult result = loadSceneString(text, "deep-key.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("nested too deeply"), std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, DeeplyNestedInlineTablesAreRefusedNotCrashed)
{
    std::string text = "[camera]\nx = ";
    for (int i = 0; i < 100000; ++i) text += "{a=";
    const SceneLoadResult result = loadSceneString(text, "deep-inline.toml");
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.errors[0].line, 2);
    EXPECT_NE(result.errors[0].message.find("exceeded maximum nested value depth"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, ThousandsOfErrorsAreCappedKeepingTheFirst)
{
    std::string text = "[camera]\n";
    for (int i = 0; i < 5000; ++i) text += "bogus" + std::to_string(i) + " = 1\n";
    const SceneLoadResult result = loadSceneString(text, "many.toml");
    ASSERT_EQ(result.errors.size(), 101u);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(result.errors[i].line, i + 2);
    EXPECT_EQ(result.errors.back().message, "4900 more errors not shown");
}

TEST(SceneLoaderBadDetails, HostileKeysAndStringsArePrintedSafely)
{
    const std::string text = std::string("[camera]\n\"bad\\u001b[31mkey\" = 1\n[render]\n") +
                             "tone_map = \"\\u0007" + std::string(500, 'x') + "\"\n";
    const SceneLoadResult result = loadSceneString(text, "hostile.toml");
    ASSERT_EQ(result.errors.size(), 2u) << allErrors(result);
    for (const SceneError& e : result.errors) {
        const std::string line = e.format();
        EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
        EXPECT_EQ(line.find('\x07'), std::string::npos) << line;
        EXPECT_LT(line.size(), 300u) << line;
    }
    EXPECT_NE(result.errors[0].message.find("unknown key 'bad\\x1b[31mkey'"), std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, RandomBytesNeverCrash)
{
    // A cheap fuzz: deterministic pseudo-random bytes, with and without a valid prefix.
    uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return static_cast<char>(state >> 24);
    };
    for (int round = 0; round < 200; ++round) {
        std::string text = round % 2 ? "[camera]\n" : "";
        const std::string alphabet = "[]{}=.,\"'#\n 0123456789abcnaiefrt-_+:\\";
        for (int i = 0; i < 200; ++i) {
            const char c = next();
            text += round % 3 ? alphabet[static_cast<unsigned char>(c) % alphabet.size()] : c;
        }
        const SceneLoadResult result = loadSceneString(text, "fuzz.toml");
        for (const SceneError& e : result.errors) EXPECT_FALSE(e.message.empty());
    }
}

TEST(SceneLoaderBadDetails, WrongTypeForEveryTableIsReported)
{
    const SceneLoadResult result =
        loadSceneString("render = 5\ncamera = \"x\"\nanimation = []\n", "tables.toml");
    ASSERT_EQ(result.errors.size(), 3u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("expected a table [render], got an integer (5)"),
              std::string::npos)
        << allErrors(result);
    EXPECT_NE(result.errors[1].message.find("expected a table [camera], got a string"),
              std::string::npos)
        << allErrors(result);
    EXPECT_NE(result.errors[2].message.find("expected a table [animation], got an array"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, JitterSeedMustFitIn32Bits)
{
    const SceneLoadResult result =
        loadSceneString("[render]\njitter_seed = 4294967296\n[camera]\n", "seed.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_NE(result.errors[0].message.find("from 0 to 4294967295, got 4294967296"),
              std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, EmptyNameIsRefused)
{
    const SceneLoadResult result =
        loadSceneString("[camera]\n[[nebula]]\nname = \"\"\n", "noname.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].keyPath, "nebula[0].name");
    EXPECT_NE(result.errors[0].message.find("expected a non-empty string"), std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, UnknownSubTableOfNebulaSuggestsTheRightOne)
{
    const SceneLoadResult result = loadSceneString(
        "[camera]\n[[nebula]]\nname = \"n\"\n[nebula.generatr]\nseed = 1\n", "sub.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].line, 4);
    EXPECT_NE(
        result.errors[0].message.find("unknown table [nebula.generatr] in [[nebula]]; did you mean "
                                      "[nebula.generator]?"),
        std::string::npos)
        << allErrors(result);
}

TEST(SceneLoaderBadDetails, ARuleIsNotCheckedWhenOneOfItsKeysIsAlreadyWrong)
{
    // shell_radius is out of range; "cavity >= shell" on top of that would only confuse.
    const SceneLoadResult result = loadSceneString(
        "[camera]\n[[nebula]]\nname = \"n\"\n[nebula.generator]\ncavity_radius = 0.3\n"
        "shell_radius = 7\n",
        "rule.toml");
    ASSERT_EQ(result.errors.size(), 1u) << allErrors(result);
    EXPECT_EQ(result.errors[0].keyPath, "nebula[0].generator.shell_radius");
}

}  // namespace
}  // namespace nebula
