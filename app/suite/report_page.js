// report.html's behaviour (app/suite/report_html.cpp writes the page around it): the filters
// and the magnifier. Every stranger's value is in the page's markup, escaped; this script
// only reads data-* attributes and never writes markup.
'use strict';
(function () {
    const byId = (id) => document.getElementById(id);
    const statusFilter = byId('status-filter');
    const modelFilter = byId('model-filter');
    const nameFilter = byId('name-filter');
    // The table's rows and the failing cases' sections, filtered alike.
    const rows = Array.from(document.querySelectorAll('#cases tbody tr'));
    const failures = Array.from(document.querySelectorAll('#failures .failure'));

    function matches(element) {
        const status = statusFilter.value, model = modelFilter.value;
        const name = nameFilter.value.trim().toLowerCase();
        if (status === 'failing' ? element.dataset.failing !== '1'
                                 : status !== '' && element.dataset.status !== status)
            return false;
        if (model !== '' && element.dataset.model !== model) return false;
        return name === '' || element.dataset.name.toLowerCase().includes(name);
    }

    function applyFilters() {
        let shown = 0;
        for (const row of rows) {
            const show = matches(row);
            row.classList.toggle('hidden', !show);
            shown += show;
        }
        let failuresShown = 0;
        for (const failure of failures) {
            const show = matches(failure);
            failure.classList.toggle('hidden', !show);
            failuresShown += show;
        }
        byId('shown').textContent = `${shown} of ${rows.length} cases shown`;
        const heading = byId('failures-shown');
        if (heading) heading.textContent = `${failuresShown} of ${failures.length} shown`;
    }

    for (const control of [statusFilter, modelFilter]) control.addEventListener('change', applyFilters);
    nameFilter.addEventListener('input', applyFilters);
    // A count is a shortcut to its status.
    for (const count of document.querySelectorAll('#counts li[data-status]')) {
        count.addEventListener('click', () => {
            statusFilter.value = count.dataset.status;
            applyFilters();
        });
    }

    // The magnifier: the pointer over any of a case's three images shows the same pixel of all
    // three, enlarged, and its coordinates (row 0 at the top, as compare's "at (x, y)").
    const kZoom = 8; // screen pixels per image pixel in the lens
    function showLenses(trio, event) {
        const over = event.currentTarget;
        const box = over.getBoundingClientRect();
        if (!over.naturalWidth || box.width === 0 || box.height === 0) return;
        const u = Math.min(Math.max((event.clientX - box.left) / box.width, 0), 0.999999);
        const v = Math.min(Math.max((event.clientY - box.top) / box.height, 0), 0.999999);
        const x = Math.floor(u * over.naturalWidth), y = Math.floor(v * over.naturalHeight);
        for (const image of trio.querySelectorAll('img')) {
            const lens = image.parentElement.querySelector('.lens');
            if (!image.naturalWidth) continue;
            const size = lens.offsetWidth || 128;
            const px = Math.floor(u * image.naturalWidth), py = Math.floor(v * image.naturalHeight);
            lens.style.left = `${image.offsetLeft + u * image.offsetWidth - size / 2}px`;
            lens.style.top = `${image.offsetTop + v * image.offsetHeight - size / 2}px`;
            lens.style.backgroundImage = `url("${image.currentSrc}")`;
            lens.style.backgroundSize =
                `${image.naturalWidth * kZoom}px ${image.naturalHeight * kZoom}px`;
            lens.style.backgroundPosition =
                `${size / 2 - (px + 0.5) * kZoom}px ${size / 2 - (py + 0.5) * kZoom}px`;
            lens.dataset.x = px;
            lens.dataset.y = py;
            lens.classList.add('shown');
        }
        const pointer = trio.parentElement.querySelector('.pointer');
        pointer.textContent = `pixel (${x}, ${y})`;
        pointer.dataset.x = x;
        pointer.dataset.y = y;
    }
    function hideLenses(trio) {
        for (const lens of trio.querySelectorAll('.lens')) lens.classList.remove('shown');
    }
    for (const trio of document.querySelectorAll('.trio')) {
        for (const image of trio.querySelectorAll('img')) {
            image.addEventListener('mousemove', (event) => showLenses(trio, event));
            image.addEventListener('mouseleave', () => hideLenses(trio));
        }
    }
    applyFilters();
})();
