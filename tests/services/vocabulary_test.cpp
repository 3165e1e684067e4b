// Each registry against its enum in idl/ehs_topics.idl: every enumerator has
// exactly one row (same position, same name) and every row one enumerator.
// The IDL is read as text, so a law or mode added on one side only fails here.

#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/control_law_factory.h"
#include "idl/ehs_topics.h"
#include "supervisor/command_source.h"
#include "supervisor/mode.h"

namespace ehs {
namespace {

std::string idl_text() {
  std::ifstream in(EHS_TOPICS_IDL);
  std::stringstream s;
  s << in.rdbuf();
  // Comments out, so a name in a comment is no enumerator.
  return std::regex_replace(s.str(), std::regex("//[^\n]*"), "");
}

std::vector<std::string> enumerators(const std::string& enum_name) {
  const std::regex decl("enum\\s+" + enum_name + "\\s*\\{([^}]*)\\}");
  std::smatch m;
  const std::string text = idl_text();
  if (!std::regex_search(text, m, decl)) return {};
  std::vector<std::string> out;
  const std::string body = m[1].str();
  const std::regex word("[A-Z_][A-Z0-9_]*");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), word); it != std::sregex_iterator();
       ++it) {
    out.push_back(it->str());
  }
  return out;
}

std::string upper(std::string_view s) {
  std::string out;
  for (char c : s) out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// The IDL spells a row's name in capitals after the prefix, optionally with a
// qualifier ("switch" -> MODE_CMD_SWITCH_LAW).
bool names_match(const std::string& enumerator, const std::string& prefix, std::string_view name) {
  const std::string stem = prefix + upper(name);
  return enumerator == stem || enumerator.rfind(stem + "_", 0) == 0;
}

TEST(Vocabulary, TheIdlIsRead) {
  EXPECT_EQ(enumerators("ControlLawId").size(), 3u) << "cannot read " << EHS_TOPICS_IDL;
}

TEST(Vocabulary, ControlLawsAreTheControlLawIdEnum) {
  const auto idl = enumerators("ControlLawId");
  const auto& laws = control::control_laws();
  ASSERT_EQ(idl.size(), laws.size());
  for (std::size_t i = 0; i < laws.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(laws[i].id), i) << laws[i].name;
    EXPECT_TRUE(names_match(idl[i], "LAW_", laws[i].name)) << idl[i] << " vs " << laws[i].name;
  }
  static_assert(static_cast<int>(msg::LAW_NARC) == static_cast<int>(control::LawId::kNarc));
}

TEST(Vocabulary, ModesAreTheSupervisorModeEnum) {
  const auto idl = enumerators("SupervisorMode");
  ASSERT_EQ(idl.size(), static_cast<std::size_t>(supervisor::kModeCount));
  for (int i = 0; i < supervisor::kModeCount; ++i) {
    const auto name = supervisor::to_string(static_cast<supervisor::Mode>(i));
    EXPECT_TRUE(names_match(idl[static_cast<std::size_t>(i)], "MODE_", name)) << name;
  }
  static_assert(static_cast<int>(msg::MODE_ESTOP) == static_cast<int>(supervisor::Mode::kEstop));
}

TEST(Vocabulary, CommandsAreTheModeCommandKindEnum) {
  const auto idl = enumerators("ModeCommandKind");
  ASSERT_EQ(idl.size(), static_cast<std::size_t>(supervisor::kCommandKindCount));
  for (int i = 0; i < supervisor::kCommandKindCount; ++i) {
    const auto kind = static_cast<supervisor::CommandKind>(i);
    const auto name = supervisor::to_string(kind);
    EXPECT_TRUE(names_match(idl[static_cast<std::size_t>(i)], "MODE_CMD_", name)) << name;
    EXPECT_EQ(supervisor::parse_command_kind(name), kind);
  }
  EXPECT_FALSE(supervisor::parse_command_kind("launch").has_value());
  static_assert(static_cast<int>(msg::MODE_CMD_SWITCH_LAW) ==
                static_cast<int>(supervisor::CommandKind::kSwitchLaw));
}

// The command sources: one row per CommandSource enumerator, in order, named
// after it (COMMAND_FROM_REQUEST is the row "from_request").
TEST(Vocabulary, CommandSourcesAreTheCommandSourceEnum) {
  const auto idl = enumerators("CommandSource");
  const auto& rows = supervisor::command_sources();
  ASSERT_EQ(idl.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(rows[i].source), i) << rows[i].name;
    EXPECT_EQ(idl[i], "COMMAND_" + upper(rows[i].name)) << rows[i].name;
    EXPECT_EQ(supervisor::find_command_source(static_cast<std::uint32_t>(i)), &rows[i]);
    EXPECT_FALSE(rows[i].text.empty());
  }
  EXPECT_EQ(supervisor::find_command_source(static_cast<std::uint32_t>(rows.size())), nullptr);
  static_assert(static_cast<int>(msg::COMMAND_POSITION_HOLD) ==
                static_cast<int>(supervisor::CommandSource::kPositionHold));
}

}  // namespace
}  // namespace ehs
