/* The pages' words in the page's language: the translation catalogue (locale/, served as
   /words/<language>.js, which sets COMPTINE_WORDS before this file runs), looked up by the
   English words as the code writes them.

     _("Start")                                   the word, translated
     _("Line {n} of {m}", {n: 2, m: 8})          placeholders filled in
     ngettext("{n} trial", "{n} trials", k)       the form for k (k fills {n})
     Words.number(0.25, 2), Words.dateTime(date)  as the language writes them

   ES5 (the tablet loads it): no arrow functions, let/const or template literals.
   scripts/words.py gathers every _() and ngettext() of web/static into the catalogue, so the
   words must be literal strings, not template literals or concatenations. */
(function (root) {
  "use strict";
  var table = root.COMPTINE_WORDS || {
    language: "en",
    messages: {},
    plural: function (n) { return n !== 1; }
  };

  function fill(text, values) {
    if (!values) return text;
    return text.replace(/\{(\w+)\}/g, function (whole, name) {
      return Object.prototype.hasOwnProperty.call(values, name) ? String(values[name]) : whole;
    });
  }

  function gettext(message, values) {
    var found = table.messages[message];
    return fill(typeof found === "string" ? found : message, values);
  }

  function ngettext(singular, plural, n, values) {
    var forms = table.messages[singular];
    var index = Number(table.plural(n));
    var text;
    if (forms instanceof Array) text = forms[Math.min(index, forms.length - 1)];
    else text = index === 0 ? singular : plural;
    var all = { n: n };
    for (var name in values || {}) {
      if (Object.prototype.hasOwnProperty.call(values, name)) all[name] = values[name];
    }
    return fill(text, all);
  }

  function number(value, digits) {
    var places = digits === undefined ? 0 : digits;
    if (root.Intl && root.Intl.NumberFormat) {
      return new root.Intl.NumberFormat(table.language, {
        minimumFractionDigits: places, maximumFractionDigits: places
      }).format(value);
    }
    var text = Number(value).toFixed(places);
    return table.language === "fr" ? text.replace(".", ",") : text;
  }

  function dateTime(date, withTime) {
    var options = { year: "numeric", month: "2-digit", day: "2-digit" };
    if (withTime !== false) { options.hour = "2-digit"; options.minute = "2-digit"; }
    if (root.Intl && root.Intl.DateTimeFormat) {
      return new root.Intl.DateTimeFormat(table.language, options).format(date);
    }
    return date.toLocaleString();
  }

  function time(date) {
    if (root.Intl && root.Intl.DateTimeFormat) {
      return new root.Intl.DateTimeFormat(table.language, {
        hour: "2-digit", minute: "2-digit", second: "2-digit"
      }).format(date);
    }
    return date.toLocaleTimeString();
  }

  root._ = gettext;
  root.ngettext = ngettext;
  root.Words = {
    language: table.language,
    gettext: gettext,
    ngettext: ngettext,
    number: number,
    dateTime: dateTime,
    time: time
  };
})(window);
