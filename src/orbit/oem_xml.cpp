// The XML form of the OEM (CCSDS 505.0-B "XML Specification for Navigation Data Messages", the
// <oem> message of 502.0-B-2/B-3 §8), read with libxml2 and written as text. Each XML element is
// one KVN statement (the NDM/XML keyword elements carry the KVN keyword names), so the XML is
// read by translating it to the KVN text it stands for, line by line, and parsing that with the
// one KVN grammar of oem.cpp: every check (mandatory keywords, epochs, value sets, covariance
// rows) holds in both forms, and an error names the XML line the statement came from. Writing
// goes the other way: the KVN text of formatOem, element by element.
//
//   <oem id="CCSDS_OEM_VERS" version="3.0"> <header> COMMENT* CLASSIFICATION? CREATION_DATE
//   ORIGINATOR MESSAGE_ID? </header> <body> (<segment> <metadata> ... </metadata> <data> COMMENT*
//   <stateVector> EPOCH X Y Z X_DOT Y_DOT Z_DOT [X_DDOT Y_DDOT Z_DDOT] </stateVector>*
//   <covarianceMatrix> COMMENT* EPOCH COV_REF_FRAME? CX_X CY_X CY_Y ... CZ_DOT_Z_DOT
//   </covarianceMatrix>* </data> </segment>)+ </body> </oem>
//
// Units attributes (units="km", "km/s", "km/s**2", "km**2", "km**2/s", "km**2/s**2") are optional
// and, when present, must be the standard's. No DTD or network access (XML_PARSE_NONET, no entity
// substitution). The schema (ndmxml master XSD) is not available offline; the structure above is
// checked here instead.
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"
#include "oem_internal.hpp"

namespace lnss::orbit::detail {
namespace {

constexpr std::array<const char*, 21> kCovarianceElements = {
    "CX_X",     "CY_X",     "CY_Y",     "CZ_X",         "CZ_Y",         "CZ_Z",         "CX_DOT_X",
    "CX_DOT_Y", "CX_DOT_Z", "CX_DOT_X_DOT", "CY_DOT_X", "CY_DOT_Y",     "CY_DOT_Z",     "CY_DOT_X_DOT",
    "CY_DOT_Y_DOT", "CZ_DOT_X", "CZ_DOT_Y", "CZ_DOT_Z", "CZ_DOT_X_DOT", "CZ_DOT_Y_DOT", "CZ_DOT_Z_DOT"};
constexpr std::array<const char*, 9> kStateElements = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT", "X_DDOT", "Y_DDOT", "Z_DDOT"};

//! The units attribute the standard gives element `name` (502.0-B-3 §7.7.2: km, km/s, km/s**2;
//! covariance km**2, km**2/s, km**2/s**2 by the number of velocity factors).
std::string unitsOf(std::string_view name) {
  auto count = [&](std::string_view what) {
    int c = 0;
    for (std::size_t at = name.find(what); at != std::string_view::npos; at = name.find(what, at + 1)) ++c;
    return c;
  };
  if (std::find(kCovarianceElements.begin(), kCovarianceElements.end(), name) != kCovarianceElements.end()) {
    const int dots = count("_DOT");
    return dots == 0 ? "km**2" : dots == 1 ? "km**2/s" : "km**2/s**2";
  }
  if (count("_DDOT") > 0) return "km/s**2";
  if (count("_DOT") > 0) return "km/s";
  return "km";
}

std::string name(const xmlNode* n) { return reinterpret_cast<const char*>(n->name); }

class XmlToKvn {
 public:
  XmlToKvn(const std::string& source) : source_(source) {}

  void fail(const xmlNode* n, const std::string& field, const std::string& expected, const std::string& detail = {}) const {
    throw InputError(source_, n ? static_cast<std::size_t>(xmlGetLineNo(n)) : 0, field, expected, detail);
  }

  //! The element children of n (text and comments between them must be blank).
  std::vector<const xmlNode*> elements(const xmlNode* n) const {
    std::vector<const xmlNode*> out;
    for (const xmlNode* c = n->children; c; c = c->next) {
      if (c->type == XML_ELEMENT_NODE) {
        out.push_back(c);
      } else if (c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) {
        const char* t = reinterpret_cast<const char*>(c->content);
        if (t && !text::trim(t).empty()) fail(c, name(n), "elements only inside <" + name(n) + ">", "got text '" + std::string(text::trim(t)).substr(0, 40) + "'");
      }
    }
    return out;
  }

  //! The trimmed text of a leaf element (no element children, one line).
  std::string value(const xmlNode* n) const {
    std::string v;
    for (const xmlNode* c = n->children; c; c = c->next) {
      if (c->type == XML_ELEMENT_NODE) fail(c, name(n), "text in <" + name(n) + ">", "got an element <" + name(c) + ">");
      if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) && c->content) v += reinterpret_cast<const char*>(c->content);
    }
    const std::string t(text::trim(v));
    if (t.find_first_of("\r\n") != std::string::npos) fail(n, name(n), "a value on one line");
    return t;
  }

  void units(const xmlNode* n) const {
    xmlChar* u = xmlGetProp(n, reinterpret_cast<const xmlChar*>("units"));
    if (!u) return;
    const std::string got(reinterpret_cast<const char*>(u));
    xmlFree(u);
    const std::string want = unitsOf(name(n));
    if (got != want) fail(n, name(n), "units=\"" + want + "\" (or no units attribute)", "got units=\"" + got + "\"");
  }

  void line(const xmlNode* n, std::string text) {
    kvn_ += text;
    kvn_ += '\n';
    lines_.push_back(static_cast<std::size_t>(xmlGetLineNo(n)));
  }
  void keyword(const xmlNode* n) {
    const std::string k = name(n), v = value(n);
    line(n, k == "COMMENT" ? (v.empty() ? "COMMENT" : "COMMENT " + v) : k + " = " + v);
  }

  void root(const xmlNode* r) {
    if (name(r) != "oem") fail(r, "oem", "an <oem> root element (CCSDS 505.0-B)", "got <" + name(r) + ">");
    xmlChar* id = xmlGetProp(r, reinterpret_cast<const xmlChar*>("id"));
    xmlChar* version = xmlGetProp(r, reinterpret_cast<const xmlChar*>("version"));
    const std::string ids = id ? reinterpret_cast<const char*>(id) : "", vs = version ? reinterpret_cast<const char*>(version) : "";
    xmlFree(id);
    xmlFree(version);
    if (ids != "CCSDS_OEM_VERS") fail(r, "id", "id=\"CCSDS_OEM_VERS\" on <oem>", "got '" + ids + "'");
    line(r, "CCSDS_OEM_VERS = " + vs);
    const auto parts = elements(r);
    if (parts.size() != 2 || name(parts[0]) != "header" || name(parts[1]) != "body")
      fail(r, "oem", "<header> then <body> in <oem>");
    for (const xmlNode* k : elements(parts[0])) keyword(k);
    const auto segments = elements(parts[1]);
    if (segments.empty()) fail(parts[1], "segment", "at least one <segment> in <body>");
    for (const xmlNode* s : segments) segment(s);
  }

  void segment(const xmlNode* s) {
    if (name(s) != "segment") fail(s, name(s), "<segment> in <body>");
    const auto parts = elements(s);
    if (parts.size() != 2 || name(parts[0]) != "metadata" || name(parts[1]) != "data")
      fail(s, "segment", "<metadata> then <data> in <segment>");
    line(parts[0], "META_START");
    for (const xmlNode* k : elements(parts[0])) keyword(k);
    line(parts[0], "META_STOP");
    bool covariance = false;
    for (const xmlNode* d : elements(parts[1])) {
      const std::string n = name(d);
      if (n == "COMMENT" && !covariance) {
        keyword(d);
      } else if (n == "stateVector" && !covariance) {
        stateVector(d);
      } else if (n == "covarianceMatrix") {
        if (!covariance) line(d, "COVARIANCE_START");
        covariance = true;
        covarianceMatrix(d);
      } else {
        fail(d, n, covariance ? "<covarianceMatrix> after the first one" : "COMMENT, <stateVector> or <covarianceMatrix> in <data>");
      }
    }
    if (covariance) line(parts[1], "COVARIANCE_STOP");
  }

  void stateVector(const xmlNode* v) {
    const auto e = elements(v);
    if (e.size() != 7 && e.size() != 10) fail(v, "stateVector", "EPOCH, X .. Z_DOT and optionally X_DDOT .. Z_DDOT", "got " + std::to_string(e.size()) + " elements");
    if (name(e[0]) != "EPOCH") fail(e[0], name(e[0]), "EPOCH first in <stateVector>");
    std::string text = value(e[0]);
    for (std::size_t i = 1; i < e.size(); ++i) {
      if (name(e[i]) != kStateElements[i - 1]) fail(e[i], name(e[i]), std::string("<") + kStateElements[i - 1] + "> here in <stateVector>");
      units(e[i]);
      const std::string x = value(e[i]);
      if (x.empty() || x.find_first_of(" \t") != std::string::npos) fail(e[i], name(e[i]), "one number");
      text += ' ' + x;
    }
    line(v, text);
  }

  void covarianceMatrix(const xmlNode* m) {
    std::size_t k = 0, element = 0;
    std::string row;
    for (const xmlNode* e : elements(m)) {
      const std::string n = name(e);
      if (n == "COMMENT" || n == "EPOCH" || n == "COV_REF_FRAME") {
        if (element > 0) fail(e, n, "COMMENT, EPOCH and COV_REF_FRAME before the matrix elements");
        keyword(e);
        continue;
      }
      if (element >= kCovarianceElements.size() || n != kCovarianceElements[element])
        fail(e, n, element < kCovarianceElements.size() ? std::string("<") + kCovarianceElements[element] + "> here (lower triangle, row by row)"
                                                        : "21 covariance elements");
      units(e);
      const std::string x = value(e);
      if (x.empty() || x.find_first_of(" \t") != std::string::npos) fail(e, n, "one number");
      row += (row.empty() ? "" : " ") + x;
      ++element;
      if (element == (k + 1) * (k + 2) / 2) {  // the end of lower-triangle row k
        line(e, row);
        row.clear();
        ++k;
      }
    }
    if (element != kCovarianceElements.size()) fail(m, "covarianceMatrix", "21 covariance elements (CX_X .. CZ_DOT_Z_DOT)", "got " + std::to_string(element));
  }

  std::string kvn_;
  std::vector<std::size_t> lines_;

 private:
  const std::string& source_;
};

std::string escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

bool looksLikeXml(std::string_view text) {
  std::string_view t = text;
  if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF && static_cast<unsigned char>(t[1]) == 0xBB &&
      static_cast<unsigned char>(t[2]) == 0xBF)
    t.remove_prefix(3);  // UTF-8 byte order mark
  t = text::trim(t);
  return !t.empty() && t.front() == '<';
}

OemFile parseOemXml(std::string_view text, const std::string& source) {
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(source, 0, "XML", "an XML file under 2 GiB (libxml2's in-memory limit)", "got " + std::to_string(text.size()) + " bytes");
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (!ctxt) throw InputError(source, 0, "XML", "memory for an XML parser");
  xmlDocPtr doc = xmlCtxtReadMemory(ctxt, text.data(), static_cast<int>(text.size()), source.c_str(), nullptr,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (!doc) {
    const xmlError* e = xmlCtxtGetLastError(ctxt);
    const std::size_t at = e ? static_cast<std::size_t>(e->line) : 0;
    std::string msg = e && e->message ? std::string(text::trim(e->message)) : "unreadable";
    xmlFreeParserCtxt(ctxt);
    throw InputError(source, at, "XML", "well-formed XML (CCSDS 505.0-B)", msg);
  }
  XmlToKvn t(source);
  try {
    const xmlNode* r = xmlDocGetRootElement(doc);
    if (!r) t.fail(nullptr, "oem", "an <oem> root element");
    t.root(r);
  } catch (...) {
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    throw;
  }
  xmlFreeDoc(doc);
  xmlFreeParserCtxt(ctxt);
  return parseOemKvn(t.kvn_, source, &t.lines_);
}

std::string kvnToXml(std::string_view kvn) {
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos < kvn.size();) {
    const std::size_t nl = kvn.find('\n', pos);
    const std::string_view l = text::trim(kvn.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    if (!l.empty()) lines.push_back(l);
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  auto split = [](std::string_view l) {
    const std::size_t eq = l.find('=');
    return std::pair{text::trim(l.substr(0, eq)), text::trim(l.substr(eq + 1))};
  };
  auto element = [](std::string& o, int indent, std::string_view key, std::string_view value, bool with_units) {
    o.append(static_cast<std::size_t>(indent), ' ');
    o += "<" + std::string(key);
    if (with_units) o += " units=\"" + unitsOf(key) + "\"";
    o += ">" + escape(value) + "</" + std::string(key) + ">\n";
  };
  auto comment = [&](std::string& o, int indent, std::string_view l) { element(o, indent, "COMMENT", text::trim(l.substr(7)), false); };
  const std::string version(split(lines.at(0)).second);
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<oem xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"";
  if (version != "3.0") o += " xsi:noNamespaceSchemaLocation=\"http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd\"";
  o += " id=\"CCSDS_OEM_VERS\" version=\"" + version + "\">\n  <header>\n";
  std::size_t i = 1;
  for (; i < lines.size() && lines[i] != "META_START"; ++i) {
    if (lines[i].rfind("COMMENT", 0) == 0) comment(o, 4, lines[i]);
    else element(o, 4, split(lines[i]).first, split(lines[i]).second, false);
  }
  o += "  </header>\n  <body>\n";
  while (i < lines.size()) {
    o += "    <segment>\n      <metadata>\n";
    for (++i; lines[i] != "META_STOP"; ++i) {
      if (lines[i].rfind("COMMENT", 0) == 0) comment(o, 8, lines[i]);
      else element(o, 8, split(lines[i]).first, split(lines[i]).second, false);
    }
    o += "      </metadata>\n      <data>\n";
    for (++i; i < lines.size() && lines[i] != "META_START" && lines[i] != "COVARIANCE_START"; ++i) {
      if (lines[i].rfind("COMMENT", 0) == 0) {
        comment(o, 8, lines[i]);
        continue;
      }
      const auto tok = text::words(lines[i]);
      o += "        <stateVector>\n";
      element(o, 10, "EPOCH", tok[0], false);
      for (std::size_t k = 1; k < tok.size(); ++k) element(o, 10, kStateElements[k - 1], tok[k], true);
      o += "        </stateVector>\n";
    }
    if (i < lines.size() && lines[i] == "COVARIANCE_START") {
      bool open = false;
      std::size_t e = 0;
      for (++i; lines[i] != "COVARIANCE_STOP"; ++i) {
        const std::string_view l = lines[i];
        const bool kw = l.rfind("COMMENT", 0) == 0 || l.find('=') != std::string_view::npos;
        if (kw && (!open || e == kCovarianceElements.size())) {
          if (open) o += "        </covarianceMatrix>\n";
          o += "        <covarianceMatrix>\n";
          open = true;
          e = 0;
        }
        if (l.rfind("COMMENT", 0) == 0) comment(o, 10, l);
        else if (kw) element(o, 10, split(l).first, split(l).second, false);
        else
          for (std::string_view x : text::words(l)) element(o, 10, kCovarianceElements[e++], x, true);
      }
      if (open) o += "        </covarianceMatrix>\n";
      ++i;
    }
    o += "      </data>\n    </segment>\n";
  }
  o += "  </body>\n</oem>\n";
  return o;
}

}  // namespace lnss::orbit::detail
