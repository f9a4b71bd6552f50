#include "model/mandarin_finals.h"

#include <sstream>

namespace dvm::model::mandarin {

// Compound finals are sequences of the single-shape visemes, following the Mandarin viseme
// table of the Crystal TTVS project (Tsinghua, the paper's lab; FapMandarin.cpp:
// ia = i + a, uang = u + ang, üe = ü + e …), refined where dvm's inventory is finer:
// - glides (medial i, u, ü) take about a quarter of the final, the nucleus the most;
// - off-glides (the -i of ai/ei/uai/uei, the -u/-o of ao/ou/iao/iou) about 40 %;
// - nasal codas become the initial of the same place of articulation: -n the `n` viseme
//   (tongue tip closure, lips relaxed), -ng the `g` viseme (velar closure);
// - ong is [ʊŋ] (u + g), iong is [yŋ] (ü + g), ian keeps the `a` shape as the TTVS table
//   does (i + an), io (yo) is i + o;
// - the apical vowel of zhi/chi/shi/ri/zi/ci/si is its own viseme `ii`.
const std::vector<FinalDecomposition>& FinalTable() {
  static const std::vector<FinalDecomposition> kTable = {
      {"a", {{"a", 1.0}}},
      {"o", {{"o", 1.0}}},
      {"e", {{"e", 1.0}}},
      {"i", {{"i", 1.0}}},
      {"u", {{"u", 1.0}}},
      {"ü", {{"v", 1.0}}},
      {"er", {{"er", 1.0}}},
      {"-i", {{"ii", 1.0}}},
      {"ai", {{"a", 0.6}, {"i", 0.4}}},
      {"ei", {{"e", 0.6}, {"i", 0.4}}},
      {"ao", {{"a", 0.6}, {"u", 0.4}}},
      {"ou", {{"o", 0.6}, {"u", 0.4}}},
      {"an", {{"a", 0.7}, {"n", 0.3}}},
      {"en", {{"e", 0.7}, {"n", 0.3}}},
      {"ang", {{"a", 0.7}, {"g", 0.3}}},
      {"eng", {{"e", 0.7}, {"g", 0.3}}},
      {"ong", {{"u", 0.7}, {"g", 0.3}}},
      {"ia", {{"i", 0.25}, {"a", 0.75}}},
      {"ie", {{"i", 0.25}, {"e", 0.75}}},
      {"io", {{"i", 0.25}, {"o", 0.75}}},
      {"iao", {{"i", 0.2}, {"a", 0.5}, {"u", 0.3}}},
      {"iou", {{"i", 0.2}, {"o", 0.5}, {"u", 0.3}}},
      {"ian", {{"i", 0.2}, {"a", 0.55}, {"n", 0.25}}},
      {"in", {{"i", 0.7}, {"n", 0.3}}},
      {"iang", {{"i", 0.2}, {"a", 0.55}, {"g", 0.25}}},
      {"ing", {{"i", 0.7}, {"g", 0.3}}},
      {"iong", {{"v", 0.7}, {"g", 0.3}}},
      {"ua", {{"u", 0.25}, {"a", 0.75}}},
      {"uo", {{"u", 0.25}, {"o", 0.75}}},
      {"uai", {{"u", 0.2}, {"a", 0.5}, {"i", 0.3}}},
      {"uei", {{"u", 0.2}, {"e", 0.5}, {"i", 0.3}}},
      {"uan", {{"u", 0.2}, {"a", 0.55}, {"n", 0.25}}},
      {"uen", {{"u", 0.2}, {"e", 0.55}, {"n", 0.25}}},
      {"uang", {{"u", 0.2}, {"a", 0.55}, {"g", 0.25}}},
      {"ueng", {{"u", 0.2}, {"e", 0.55}, {"g", 0.25}}},
      {"üe", {{"v", 0.25}, {"e", 0.75}}},
      {"üan", {{"v", 0.2}, {"a", 0.55}, {"n", 0.25}}},
      {"ün", {{"v", 0.7}, {"n", 0.3}}},
  };
  return kTable;
}

// The standard syllable table (Xinhua Zidian / GB pinyin), grouped by initial, ü as v.
// Interjections without a vowel (m, n, ng, hm, hng) and ê are left out.
const std::vector<std::string>& LegalSyllables() {
  static const std::vector<std::string> kSyllables = [] {
    const char* const kByInitial[] = {
        "a o e ai ei ao ou an en ang eng er "
        "yi ya yo ye yao you yan yin yang ying yong "
        "wu wa wo wai wei wan wen wang weng yu yue yuan yun",
        "ba bo bai bei bao ban ben bang beng bi bie biao bian bin bing bu",
        "pa po pai pei pao pou pan pen pang peng pi pie piao pian pin ping pu",
        "ma mo me mai mei mao mou man men mang meng mi mie miao miu mian min ming mu",
        "fa fo fei fou fan fen fang feng fu",
        "da de dai dei dao dou dan den dang deng dong di dia die diao diu dian ding du duo "
        "dui duan dun",
        "ta te tai tei tao tou tan tang teng tong ti tie tiao tian ting tu tuo tui tuan tun",
        "na ne nai nei nao nou nan nen nang neng nong ni nie niao niu nian nin niang ning nu "
        "nuo nuan nv nve",
        "la lo le lai lei lao lou lan lang leng long li lia lie liao liu lian lin liang ling "
        "lu luo luan lun lv lve",
        "ga ge gai gei gao gou gan gen gang geng gong gu gua guo guai gui guan gun guang",
        "ka ke kai kei kao kou kan ken kang keng kong ku kua kuo kuai kui kuan kun kuang",
        "ha he hai hei hao hou han hen hang heng hong hu hua huo huai hui huan hun huang",
        "ji jia jie jiao jiu jian jin jiang jing jiong ju jue juan jun",
        "qi qia qie qiao qiu qian qin qiang qing qiong qu que quan qun",
        "xi xia xie xiao xiu xian xin xiang xing xiong xu xue xuan xun",
        "zha zhe zhi zhai zhei zhao zhou zhan zhen zhang zheng zhong zhu zhua zhuo zhuai "
        "zhui zhuan zhun zhuang",
        "cha che chi chai chao chou chan chen chang cheng chong chu chua chuo chuai chui "
        "chuan chun chuang",
        "sha she shi shai shei shao shou shan shen shang sheng shu shua shuo shuai shui "
        "shuan shun shuang",
        "re ri rao rou ran ren rang reng rong ru rua ruo rui ruan run",
        "za ze zi zai zei zao zou zan zen zang zeng zong zu zuo zui zuan zun",
        "ca ce ci cai cao cou can cen cang ceng cong cu cuo cui cuan cun",
        "sa se si sai sao sou san sen sang seng song su suo sui suan sun",
    };
    std::vector<std::string> all;
    for (const char* group : kByInitial) {
      std::istringstream in(group);
      std::string syllable;
      while (in >> syllable) all.push_back(syllable);
    }
    return all;
  }();
  return kSyllables;
}

}  // namespace dvm::model::mandarin
