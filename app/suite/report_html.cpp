#include "suite/report_html.h"

#include <random>
#include <set>

#include <fmt/format.h>

#include "suite/attachments.h"
#include "suite/determinism.h"
#include "suite/expectations.h"
#include "suite/junit.h"
#include "suite/report_page.h"

namespace shadelab::suite {
namespace {

std::string modelOf(const std::string& caseName) { return caseName.substr(0, caseName.find('/')); }

// 128 random bits as hex: what no stranger's text written before the page can guess.
std::string randomNonce() {
    std::random_device device;
    std::string nonce;
    for (int i = 0; i < 4; ++i)
        nonce += fmt::format("{:08x}", static_cast<unsigned>(device()));
    return nonce;
}

// The attributes the script filters by.
std::string filterAttributes(const ResultRow& row) {
    return fmt::format(R"(data-status="{}" data-model="{}" data-name="{}" data-failing="{}")",
                       htmlEscaped(row.status), htmlEscaped(modelOf(row.name)),
                       htmlEscaped(row.name), failsTheRun(row.status) ? 1 : 0);
}

// Whether a row gets a section of its own: it fails the run, or it has images to look at.
bool hasSection(const ResultRow& row) { return failsTheRun(row.status) || !row.heatmap.empty(); }

std::string headerHtml(const std::vector<ResultRow>& rows, const Provenance& p,
                       const HtmlReportOptions& options) {
    const RunCounts counts = countRows(rows);
    std::string html =
        fmt::format("<header>\n<h1>shadelab suite {}</h1>\n", htmlEscaped(options.suiteName));
    html += counts.failing == 0
                ? "<p class=\"verdict passes\">nothing unexpected</p>\n"
                : fmt::format("<p class=\"verdict fails\">{} unexpected</p>\n", counts.failing);
    html += "<ul id=\"counts\">\n";
    html += fmt::format("<li data-status=\"\"><span class=\"count\">{}</span> cases</li>\n",
                        counts.total);
    for (const char* status : kStatuses)
        if (const auto it = counts.byStatus.find(status); it != counts.byStatus.end())
            html += fmt::format(R"(<li data-status="{}"{}><span class="count">{}</span> {}</li>)",
                                status, failsTheRun(status) ? " class=\"failing\"" : "", it->second,
                                status) +
                    "\n";
    html += "</ul>\n<dl class=\"provenance\">\n";
    std::vector<std::pair<std::string, std::string>> facts = {
        {"shadelab", p.version},    {"commit", p.commit},   {"date", p.date},
        {"command", p.commandLine}, {"machine", p.machine},
    };
    for (const auto& [backend, driver] : p.drivers)
        facts.emplace_back("driver " + backend, driver);
    for (const auto& [name, value] : facts)
        if (!value.empty())
            html += fmt::format("<dt>{}</dt><dd>{}</dd>\n", htmlEscaped(name), htmlEscaped(value));
    return html + "</dl>\n</header>\n";
}

std::string filtersHtml(const std::vector<ResultRow>& rows) {
    std::set<std::string> statuses, models;
    for (const ResultRow& row : rows) {
        statuses.insert(row.status);
        models.insert(modelOf(row.name));
    }
    std::string html = "<nav id=\"filters\">\n<label>status <select id=\"status-filter\">"
                       "<option value=\"\">all</option>"
                       "<option value=\"failing\">failing the run</option>";
    for (const char* status : kStatuses)
        if (statuses.contains(status))
            html += fmt::format("<option value=\"{0}\">{0}</option>", status);
    html += "</select></label>\n<label>model <select id=\"model-filter\">"
            "<option value=\"\">all</option>";
    for (const std::string& model : models)
        html += fmt::format("<option value=\"{0}\">{0}</option>", htmlEscaped(model));
    return html + "</select></label>\n<label>name <input id=\"name-filter\" type=\"search\" "
                  "placeholder=\"part of a case's name\"></label>\n"
                  "<span id=\"shown\"></span>\n</nav>\n";
}

// One of a case's three images, or why it is not there.
std::string figureHtml(const std::string& file, const std::string& caption,
                       const HtmlReportOptions& options) {
    if (!options.kept || !options.kept(file))
        return fmt::format("<figure><p class=\"missing\">{}: not kept with the run</p>"
                           "<figcaption>{}</figcaption></figure>\n",
                           htmlEscaped(file), htmlEscaped(caption));
    return fmt::format(R"(<figure><img src="{}" alt="{}" loading="lazy">)"
                       R"(<div class="lens"></div><figcaption>{}</figcaption></figure>)"
                       "\n",
                       htmlEscaped(percentEncoded(options.linkPrefix + file)), htmlEscaped(caption),
                       htmlEscaped(caption));
}

std::string commandsHtml(const ResultRow& row, const HtmlReportOptions& options) {
    std::string html;
    const std::string compare =
        options.compareCommand ? options.compareCommand(row.name) : std::string();
    if (!compare.empty())
        html += fmt::format("<p>the comparison alone:</p><pre class=\"command\">{}</pre>\n",
                            htmlEscaped(compare));
    if (!options.suiteFile.empty())
        html += fmt::format(
            "<p>the case in the suite:</p><pre class=\"command\">{}</pre>\n",
            htmlEscaped(shellCommandLine({"shadelab", "suite", "run", options.suiteFile, "--cases",
                                          exactPattern(row.name), "--out", "reproduced"})));
    return html;
}

std::string sectionHtml(const ResultRow& row, std::size_t index, const HtmlReportOptions& options) {
    std::string html = fmt::format("<article class=\"failure\" id=\"case-{}\" {}>\n<h3>{}</h3>\n",
                                   index, filterAttributes(row), htmlEscaped(row.name));
    html += fmt::format(
        "<p><span class=\"status status-{0}\">{0}</span>{1}: {2}</p>\n", htmlEscaped(row.status),
        row.expected.empty() ? "" : " (the baseline expected " + htmlEscaped(row.expected) + ")",
        htmlEscaped(row.detail));
    if (!row.heatmap.empty()) {
        html += "<div class=\"trio\">\n";
        html += figureHtml(actualFile(row.name), "result", options);
        html += figureHtml(expectedFile(row.name), "expected", options);
        html += figureHtml(heatmapFile(row.name), "heat map", options);
        html += "</div>\n<p class=\"pointer\"></p>\n";
    }
    if (const auto log = notedLog(row.detail); log && options.kept && options.kept(*log))
        html += fmt::format("<p><a href=\"{}\">the worker's log</a></p>\n",
                            htmlEscaped(percentEncoded(options.linkPrefix + *log)));
    return html + commandsHtml(row, options) + "</article>\n";
}

std::string numberCell(const std::optional<CompareResult>& c, double CompareResult::*value) {
    return c ? fmt::format("<td class=\"number\">{:.4g}</td>", (*c).*value)
             : "<td class=\"number\"></td>";
}

std::string tableHtml(const std::vector<ResultRow>& rows) {
    std::string html = "<h2>Every case</h2>\n<table id=\"cases\">\n<thead><tr><th>case</th>"
                       "<th>status</th><th>expected</th><th>max error</th><th>failing %</th>"
                       "<th>seconds</th><th>detail</th></tr></thead>\n<tbody>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const ResultRow& row = rows[i];
        const std::string name = htmlEscaped(row.name);
        const std::optional<CompareResult>& c = row.comparison;
        html += fmt::format("<tr {}><td class=\"name\">{}</td>", filterAttributes(row),
                            hasSection(row) ? fmt::format("<a href=\"#case-{}\">{}</a>", i, name)
                                            : name);
        html += fmt::format("<td class=\"status status-{0}\">{0}</td><td>{1}</td>",
                            htmlEscaped(row.status), htmlEscaped(row.expected));
        html += numberCell(c, &CompareResult::maxError);
        html += c ? fmt::format("<td class=\"number\">{:.4g}</td>", c->failingPercent())
                  : "<td class=\"number\"></td>";
        html += fmt::format("<td class=\"number\">{:.3f}</td><td class=\"detail\">{}</td></tr>\n",
                            row.seconds, htmlEscaped(row.detail));
    }
    return html + "</tbody>\n</table>\n";
}

} // namespace

std::string htmlEscaped(std::string_view text) { return xmlEscaped(text); }

std::string htmlReport(const std::vector<ResultRow>& rows, const Provenance& provenance,
                       const HtmlReportOptions& options) {
    const std::string nonce = options.nonce.empty() ? randomNonce() : options.nonce;
    const RunCounts counts = countRows(rows);
    std::string html = fmt::format(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
        "img-src 'self' file: data:; style-src 'nonce-{0}'; script-src 'nonce-{0}'; "
        "base-uri 'none'; form-action 'none'\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<title>shadelab suite {1}: {2}</title>\n<style nonce=\"{0}\">\n{3}</style>\n</head>\n"
        "<body>\n",
        nonce, htmlEscaped(options.suiteName), htmlEscaped(countsText(counts)), reportPageCss());
    html += headerHtml(rows, provenance, options) + filtersHtml(rows);
    std::size_t sections = 0;
    std::string failing;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (hasSection(rows[i])) {
            failing += sectionHtml(rows[i], i, options);
            ++sections;
        }
    if (sections > 0)
        html += fmt::format("<section id=\"failures\">\n<h2>Failing cases "
                            "<small id=\"failures-shown\"></small></h2>\n{}</section>\n",
                            failing);
    html += tableHtml(rows);
    return html + fmt::format("<script nonce=\"{}\">\n{}</script>\n</body>\n</html>\n", nonce,
                              reportPageJs());
}

} // namespace shadelab::suite
