#include <glad/gl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "embedded_test_shaders.hpp"
#include "gl_check.hpp"
#include "gl_test_context.hpp"
#include "shader_loader.hpp"
#include "shader_program.hpp"

namespace gridshadow {
namespace {

const ShaderSource prelude{"prelude.glsl", "// test prelude\n#version 330 core\n"};
const ShaderSource vertex_main{"main.vert",
                               "void main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }\n"};
// Line 3 of broken.glsl uses an undeclared name.
const ShaderSource broken{"broken.glsl",
                          "out vec4 color;\n"
                          "float ok() { return 1.0; }\n"
                          "float bad() { return undeclared_thing * GS_SCALE; }\n"
                          "void main() { color = vec4(ok() + bad()); }\n"};
const std::string defines = "#define GS_SCALE 2.0\n#define GS_OTHER 1\n";

std::string compile_error(const ProgramSources& sources) {
    try {
        const ShaderProgram program(sources);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a compile error";
    return {};
}

TEST(AssembleShader, InjectsDefinesAfterVersionAndNumbersSources) {
    const std::vector<ShaderSource> sources = {prelude, broken};
    const AssembledShader assembled = assemble_shader(sources, defines);
    ASSERT_EQ(assembled.source_names.size(), 3u);
    EXPECT_EQ(assembled.source_names[0], "prelude.glsl");
    EXPECT_EQ(assembled.source_names[1], "broken.glsl");
    EXPECT_EQ(assembled.source_names[2], "<defines>");
    const std::string& text = assembled.text;
    EXPECT_EQ(text.rfind("// test prelude\n#version 330 core\n#line 200001 2\n#define GS_SCALE", 0),
              0u)
        << text;
    EXPECT_NE(text.find("#line 3 0\n#line 100001 1\nout vec4 color;"), std::string::npos) << text;
}

TEST(AssembleShader, RequiresVersionInFirstSource) {
    const std::vector<ShaderSource> sources = {broken, prelude};
    EXPECT_THROW((void)assemble_shader(sources, ""), std::invalid_argument);
    EXPECT_THROW((void)assemble_shader({}, ""), std::invalid_argument);
}

TEST(MapShaderLog, RewritesMesaNvidiaAndAmdLocations) {
    const std::vector<std::string> names = {"a.glsl", "b.glsl"};
    EXPECT_EQ(map_shader_log("1:12(5): error: `x' undeclared", names),
              "b.glsl:12:5: error: `x' undeclared");
    EXPECT_EQ(map_shader_log("0(7) : error C1008: undefined variable \"x\"", names),
              "a.glsl:7: error C1008: undefined variable \"x\"");
    EXPECT_EQ(map_shader_log("ERROR: 1:3: 'x' : undeclared identifier", names),
              "ERROR: b.glsl:3: 'x' : undeclared identifier");
    EXPECT_EQ(map_shader_log("9:1(1): error: x\nplain line", names),
              "<source 9>:1:1: error: x\nplain line");
    // Mesa reports source 0 for some errors in other sources; the line number decides.
    EXPECT_EQ(map_shader_log("0:100003(22): error: y", names), "b.glsl:3:22: error: y");
    EXPECT_EQ(map_shader_log("1(100004) : error C0000: z", names), "b.glsl:4: error C0000: z");
    EXPECT_EQ(map_shader_log("ERROR: 0:100002: w", names), "ERROR: b.glsl:2: w");
}

TEST(ShaderProgram, CompileErrorNamesFileAndLineOfSecondSource) {
    test::osmesa_context();
    ProgramSources sources;
    sources.label = "broken_test";
    sources.vertex = {prelude, vertex_main};
    sources.fragment = {prelude, broken};
    sources.defines = defines;
    const std::string message = compile_error(sources);
    EXPECT_NE(message.find("broken_test"), std::string::npos) << message;
    EXPECT_NE(message.find("fragment"), std::string::npos) << message;
    EXPECT_NE(message.find("broken.glsl:3:"), std::string::npos) << message;
    EXPECT_EQ(message.find("prelude.glsl:"), std::string::npos) << message;
    EXPECT_NE(message.find("undeclared_thing"), std::string::npos) << message;
    EXPECT_NO_THROW(gl_check("after a failed compile"));
}

TEST(ShaderProgram, CompileErrorInFirstSourceAfterVersionAndInDefines) {
    test::osmesa_context();
    ProgramSources sources;
    sources.label = "first_source";
    sources.vertex = {prelude, vertex_main};
    sources.fragment = {{"first.frag",
                         "#version 330 core\nout vec4 color;\n\nvoid main() { color = nope; }\n"}};
    sources.defines = defines;
    std::string message = compile_error(sources);
    EXPECT_NE(message.find("first.frag:4:"), std::string::npos) << message;

    sources.fragment = {prelude,
                        {"fine.frag", "out vec4 c;\nvoid main() { c = vec4(GS_OTHER); }\n"}};
    sources.defines = "#define GS_OTHER 1\n#define GS_BAD (\nconst float x = GS_BAD;\n";
    message = compile_error(sources);
    EXPECT_NE(message.find("<defines>:3:"), std::string::npos) << message;
}

TEST(ShaderProgram, LinksEmbeddedTestShadersAndFindsUniforms) {
    test::osmesa_context();
    ProgramSources sources;
    sources.label = "triangle_ids";
    sources.vertex = load_shader_sources(test_shaders::embedded_file,
                                         {"prelude.glsl", "triangle_ids.vert"}, std::nullopt);
    sources.fragment = load_shader_sources(
        test_shaders::embedded_file, {"prelude.glsl", "common.glsl", "triangle_ids.frag"},
        std::nullopt);
    sources.defines = "#define GS_TAG_OFFSET 1\n";
    ShaderProgram program(sources);
    EXPECT_NE(program.id(), 0u);
    EXPECT_GE(program.uniform_location("u_tag"), 0);
    EXPECT_EQ(program.uniform_location("no_such_uniform"), -1);
    program.set("u_tag", 3u);
    program.set("no_such_uniform", 1.0f);  // ignored, like GL does
    EXPECT_NO_THROW(gl_check("uniforms"));
    const ShaderProgram moved = std::move(program);
    EXPECT_EQ(program.id(), 0u);  // NOLINT(bugprone-use-after-move): moved-from state is defined
    EXPECT_NE(moved.id(), 0u);
}

TEST(ShaderProgram, RejectsIncompleteStageSets) {
    ProgramSources sources;
    sources.label = "incomplete";
    sources.vertex = {prelude, vertex_main};
    EXPECT_THROW(ShaderProgram{sources}, std::invalid_argument);
}

TEST(EmbeddedShaders, ListsSortedNamesAndMatchesFilesOnDisk) {
    const auto names = test_shaders::embedded_file_names();
    const std::vector<std::string_view> expected = {"common.glsl", "prelude.glsl",
                                                    "triangle_ids.frag", "triangle_ids.vert"};
    ASSERT_EQ(std::vector<std::string_view>(names.begin(), names.end()), expected);
    const std::filesystem::path dir = GRIDSHADOW_GL_TEST_SHADER_DIR;
    for (const std::string_view name : names) {
        const std::string embedded =
            load_shader_text(test_shaders::embedded_file, name, std::nullopt);
        const std::string on_disk = load_shader_text(test_shaders::embedded_file, name, dir);
        EXPECT_EQ(embedded, on_disk) << name;
        EXPECT_FALSE(embedded.empty());
    }
    EXPECT_FALSE(test_shaders::embedded_file("missing.glsl"));
    EXPECT_THROW((void)load_shader_text(test_shaders::embedded_file, "missing.glsl", std::nullopt),
                 std::runtime_error);
    EXPECT_THROW((void)load_shader_text(test_shaders::embedded_file, "missing.glsl", dir),
                 std::runtime_error);
}

}  // namespace
}  // namespace gridshadow
