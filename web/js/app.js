// The console's entry point. Routes: #/ (home), #/live/ID (a live mission), #/review/ID (a
// recorded session); in a cluster either may name the node that owns it, #/live/ID@NODE;
// #/studies/ID (a study, for the experimenter), whose trial in flight it watches, read-only, at
// #/live/ID/watch. A study's invitation link, /?study=ID&k=TOKEN,
// opens the participant's pages instead. Each route change reloads the page, so that a view never
// inherits another's state. The operator token comes from ?token= in the URL; it is kept in this tab's
// sessionStorage and taken out of the address bar, so that it does not end up in bookmarks,
// screenshots or the history.

import { HomeView } from './home_view.js';
import { LiveView } from './live_view.js';
import { ReviewView } from './review_view.js';
import { StudyAdminView } from './study_admin_view.js';
import { StudyView, studyCredentials } from './study_view.js';
import { $ } from './dom.js';
import { nodeQuery } from './cluster.js';


function takeToken() {
  const url = new URL(location.href);
  const fromUrl = url.searchParams.get('token');
  if (fromUrl) {
    sessionStorage.setItem('swarmpilot.token', fromUrl);
    url.searchParams.delete('token');
    history.replaceState(null, '', url.pathname + url.search + url.hash);
  }
  return sessionStorage.getItem('swarmpilot.token');
}

function defaultName(token) {
  const saved = localStorage.getItem('swarmpilot.name');
  if (saved) return saved;
  return `${token ? 'operator' : 'observer'}-${Math.floor(Math.random() * 9000 + 1000)}`;
}

async function main() {
  const invited = studyCredentials(new URL(location.href));
  if (invited) {
    new StudyView(invited).start();
    return;
  }
  const token = takeToken();
  const name = defaultName(token);
  const [, kind, id, node, watch] = location.hash.match(/^#\/(live|review|studies)\/(\d+)(?:@([A-Za-z0-9_-]{1,64}))?(\/watch)?/) ?? [];
  window.addEventListener('hashchange', () => location.reload());
  if (kind === 'studies') {
    new StudyAdminView({ studyId: Number(id), token }).start();
    return;
  }
  if (!kind) {
    new HomeView({ token }).start();
    return;
  }
  $('mission-view').hidden = false;
  if (kind === 'live') {
    const view = new LiveView({ missionId: Number(id), node, token, name, watch: Boolean(watch) });
    view.start();
    const auth = token ? { headers: { Authorization: `Bearer ${token}` } } : {};
    const response = await fetch(`/api/missions/${id}${nodeQuery(node)}`, auth);
    if (response.ok) view.setWorld((await response.json()).scenario_json);
    else view.showError(`mission ${id}: ${(await response.json()).error}`);
  } else {
    const view = new ReviewView({ sessionId: Number(id), node, name, token });
    try {
      await view.load();
      view.start();
    } catch (e) {
      view.showError(e.message);
    }
  }
}

main();
