#include "report_doc.hpp"

#include <sstream>

#include "svg_plot.hpp"

namespace hvi::study {

Block heading(int level, std::string text) {
  Block b;
  b.kind = Block::Kind::heading;
  b.level = level;
  b.text = std::move(text);
  return b;
}

Block paragraph(std::string text) {
  Block b;
  b.kind = Block::Kind::paragraph;
  b.text = std::move(text);
  return b;
}

Block table_block(Table table) {
  Block b;
  b.kind = Block::Kind::table;
  b.table = std::move(table);
  return b;
}

Block image(std::string caption, std::string path, std::string svg) {
  Block b;
  b.kind = Block::Kind::image;
  b.text = std::move(caption);
  b.image_path = std::move(path);
  b.image_svg = std::move(svg);
  return b;
}

Block bullets(std::vector<std::string> items) {
  Block b;
  b.kind = Block::Kind::bullets;
  b.items = std::move(items);
  return b;
}

namespace {

// Escapes for HTML, then turns `code` and **bold** pairs into tags.
std::string inline_html(const std::string& text) {
  const std::string escaped = xml_escape(text);
  std::string out;
  bool code = false, bold = false;
  for (std::size_t i = 0; i < escaped.size(); ++i) {
    if (escaped[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && escaped.compare(i, 2, "**") == 0) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else {
      out += escaped[i];
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</b>";
  return out;
}

}  // namespace

std::string render_markdown(const std::vector<Block>& blocks) {
  std::ostringstream md;
  for (const Block& b : blocks) {
    switch (b.kind) {
      case Block::Kind::heading: md << std::string(b.level, '#') << " " << b.text << "\n\n"; break;
      case Block::Kind::paragraph: md << b.text << "\n\n"; break;
      case Block::Kind::table: md << b.table.markdown() << "\n"; break;
      case Block::Kind::image: md << "![" << b.text << "](" << b.image_path << ")\n\n"; break;
      case Block::Kind::bullets:
        for (const std::string& item : b.items) md << "- " << item << "\n";
        if (!b.items.empty()) md << "\n";
        break;
    }
  }
  return md.str();
}

std::string render_html(const std::vector<Block>& blocks, const std::string& title) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << xml_escape(title)
       << "</title>\n<style>\nbody{font-family:sans-serif;max-width:1400px;margin:2em auto;padding:0 1em;color:#222}\n"
          "table{border-collapse:collapse;margin:1em 0;font-size:13px}\n"
          "th,td{border:1px solid #ccc;padding:3px 7px}\nth{background:#f3f3f3}\ntd.n{text-align:right}\n"
          "code{background:#f3f3f3;padding:0 3px}\nfigure{margin:1em 0}\nfigcaption{color:#666;font-size:13px}\n"
          "</style>\n</head>\n<body>\n";
  for (const Block& b : blocks) {
    switch (b.kind) {
      case Block::Kind::heading:
        html << "<h" << b.level << ">" << inline_html(b.text) << "</h" << b.level << ">\n";
        break;
      case Block::Kind::paragraph: html << "<p>" << inline_html(b.text) << "</p>\n"; break;
      case Block::Kind::table: {
        html << "<table>\n<tr>";
        for (const std::string& h : b.table.header) html << "<th>" << inline_html(h) << "</th>";
        html << "</tr>\n";
        for (const auto& row : b.table.rows) {
          html << "<tr>";
          for (std::size_t j = 0; j < row.size(); ++j)
            html << (j < b.table.left_columns ? "<td>" : "<td class=\"n\">") << inline_html(row[j]) << "</td>";
          html << "</tr>\n";
        }
        html << "</table>\n";
        break;
      }
      case Block::Kind::image:
        html << "<figure>\n";
        if (!b.image_svg.empty()) {
          // Inline SVG: drop an XML declaration if any; the <svg> element is valid HTML5 as it is.
          const std::size_t start = b.image_svg.find("<svg");
          html << (start == std::string::npos ? b.image_svg : b.image_svg.substr(start));
        } else {
          html << "<img src=\"" << xml_escape(b.image_path) << "\" alt=\"" << xml_escape(b.text) << "\">";
        }
        html << "\n<figcaption>" << inline_html(b.text) << "</figcaption>\n</figure>\n";
        break;
      case Block::Kind::bullets:
        html << "<ul>\n";
        for (const std::string& item : b.items) html << "<li>" << inline_html(item) << "</li>\n";
        html << "</ul>\n";
        break;
    }
  }
  html << "</body>\n</html>\n";
  return html.str();
}

}  // namespace hvi::study
