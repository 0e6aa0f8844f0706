// Input options shared by calibrate and inspect (input_options.hpp): the command line's side.
#include "input_options.hpp"

#include "camimu/pipeline/calibrate_options.hpp"

namespace camimu::app {

void add_input_options(CLI::App* sub, InputArgs& a) {
  for (const InputFlag& f : kInputFlags) {
    CLI::Option* o = sub->add_option(f.flag, a.*f.value, f.help);
    const std::vector<std::string> words = word_list(f.words);
    if (!words.empty()) o->check(CLI::IsMember(words));
    if (f.value == &InputArgs::config) o->check(CLI::ExistingFile);
  }
}

}  // namespace camimu::app
