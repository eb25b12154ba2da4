// Small pieces of HTML for the site's pages: escaping, the page shell (head,
// navigation, footer), names that are safe as file names, sizes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace objscan::site {

// Escapes &, <, >, " and ' for text and attribute values.
std::string escape(std::string_view text);

// A file name for a category: lower-case letters, digits and '-' ("potted
// plant" -> "potted-plant"), with a hash of the name appended when that
// changes it, so that distinct names never share a file.
std::string slug(std::string_view name);

// A scan id as a file name: itself when it is made of letters, digits,
// '.', '_' and '-' (Redwood ids are digits), else slug(id).
std::string file_name(std::string_view id);

// "1.2 MB", "830 KB", "512 B".
std::string human_bytes(std::uintmax_t bytes);

// A page: doctype, head (title, style.css at `root`, extra head HTML), a
// navigation bar back to the index, `body`, and a footer. `root` is the
// relative path to the site's top ("" or "../").
std::string page(std::string_view title, std::string_view root, std::string_view body, std::string_view head = {});

}  // namespace objscan::site
